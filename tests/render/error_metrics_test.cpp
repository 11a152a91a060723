// The error measures on hand-made films and images: exact values, size
// checks, and the bitwise film comparator the scaling tool relies on.
#include "render/error_metrics.h"
#include "core/input_error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tessera {
namespace {

Film two_pixel_film() {
  Film f(2, 1);
  f.at(0, 0).add(vec3(1.0f, 2.0f, 0.0f));
  f.at(0, 0).add(vec3(3.0f, 2.0f, 0.0f));
  f.at(1, 0).add(vec3(0.5f, 0.5f, 0.5f));
  f.at(1, 0).add(vec3(0.5f, 0.5f, 0.5f));
  return f;
}

TEST(EstimatedRelMse, MatchesHandComputedValue) {
  // Pixel 0, red: samples 1 and 3 → mean 2, sample variance 2, Var(mean) 1.
  // Every other channel has two equal samples: no variance.
  const auto est = estimated_relmse(two_pixel_film(), 0.01);
  ASSERT_TRUE(est.has_value());
  EXPECT_NEAR(*est, (1.0 / (4.0 + 0.01)) / 6.0, 1e-15);
}

TEST(EstimatedRelMse, NeedsTwoSamplesInEveryPixel) {
  Film f = two_pixel_film();
  f.at(1, 0) = FilmPixel{};
  f.at(1, 0).add(vec3(1.0f));
  EXPECT_FALSE(estimated_relmse(f).has_value());
}

TEST(ReferenceError, MatchesHandComputedValue) {
  const Film f = two_pixel_film();  // means (2,2,0) and (0.5,0.5,0.5)
  RgbImage ref{2, 1, {1.0f, 2.0f, 0.0f, 0.5f, 0.5f, 1.5f}};
  const ReferenceError e = reference_error(f, ref, 0.01);
  EXPECT_NEAR(e.mse, (1.0 + 1.0) / 6.0, 1e-12);                        // errors 1 (red of 0) and 1 (blue of 1)
  EXPECT_NEAR(e.relmse, (1.0 / 1.01 + 1.0 / (2.25 + 0.01)) / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(reference_error(RgbImage{2, 1, f.rgb()}, ref, 0.01).relmse, e.relmse);
}

TEST(ReferenceError, SizeMismatchNamesTheReference) {
  const Film f = two_pixel_film();
  try {
    (void)reference_error(f, RgbImage{1, 2, std::vector<float>(6, 0.0f)});
    FAIL() << "no error for a 1x2 reference against a 2x1 film";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "reference");
    EXPECT_NE(std::string(e.what()).find("1x2"), std::string::npos) << e.what();
  }
}

TEST(CompareFilms, IdenticalFilmsAreIdentical) {
  const FilmDiff d = compare_films(two_pixel_film(), two_pixel_film());
  EXPECT_TRUE(d.identical);
  EXPECT_EQ(d.differing_pixels, 0u);
  EXPECT_TRUE(d.reason.empty());
}

TEST(CompareFilms, DetectsOneUlpInOneSum) {
  const Film a = two_pixel_film();
  Film b = a;
  b.at(1, 0).sum[2] = std::nextafter(b.at(1, 0).sum[2], 2.0);
  const FilmDiff d = compare_films(a, b);
  EXPECT_FALSE(d.identical);
  EXPECT_EQ(d.differing_pixels, 1u);
  EXPECT_EQ(d.first_x, 1);
  EXPECT_EQ(d.first_y, 0);
  EXPECT_GT(d.max_abs_mean_diff, 0.0);
  EXPECT_FALSE(d.reason.empty());
}

TEST(CompareFilms, DetectsSumOfSquaresCountAndSize) {
  const Film a = two_pixel_film();
  Film b = a;
  b.at(0, 0).sum_sq[0] += 1.0;  // same mean, different variance
  EXPECT_FALSE(compare_films(a, b).identical);
  Film c = a;
  c.at(0, 0).n += 1;
  EXPECT_FALSE(compare_films(a, c).identical);
  EXPECT_FALSE(compare_films(a, Film(1, 2)).identical);
  // −0 and +0 are equal as numbers but not as bits: a determinism check says so.
  Film z1(1, 1), z2(1, 1);
  z2.at(0, 0).sum[0] = -0.0;
  EXPECT_FALSE(compare_films(z1, z2).identical);
}

}  // namespace
}  // namespace tessera
