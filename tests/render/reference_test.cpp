// Independent reference: scenes/cornell-bunny.gltf rendered by Mitsuba 3
// (scenes/refs/cornell-bunny-500-d10.exr, 2048 spp, depth 10 in our
// convention). We render the same scene cheaply (500x500, 2x2 spp, 2
// threads) and require
//   1. each channel's image mean within 4 standard errors of the reference's, and
//   2. the per-pixel squared error consistent with our own variance
//      estimate (a chi-square-like ratio close to 1; see below).
#include "io/exr_io.h"
#include "io/gltf_loader.h"
#include "scheduler/render_scene.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tessera {
namespace {

constexpr int kReferenceSpp = 2048;

struct Fixture {
  Scene scene = load_gltf_file(test::source_path("scenes/cornell-bunny.gltf"));
  RgbImage ref = read_image(test::source_path("scenes/refs/cornell-bunny-500-d10.exr"));
  ArenaPool pool;
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

RenderConfig reference_setup() {
  RenderConfig cfg;  // 500x500, depth 10, NEE at the last vertex: the reference's setup
  cfg.spp = {2, 2};
  cfg.threads = 2;
  return cfg;
}

/// The default sampler (halton-owen) at 2x2 spp.
const Film& default_render() {
  static const Film film = render_scene(fixture().pool, fixture().scene, reference_setup()).film;
  return film;
}

/// Four independent 1-spp renders (independent sampler, seeds 1-4) merged
/// into one 4-spp film: plain i.i.d. samples per pixel, without the 2x2
/// pixel strata a single 2x2-spp render would use (strata make the error
/// smaller than s²/n, as QMC does).
const Film& iid_render() {
  static const Film film = [] {
    RenderConfig cfg = reference_setup();
    cfg.spp = {1, 1};
    cfg.sampler = SamplerType::Independent;
    Film merged(cfg.width, cfg.height);
    for (uint64_t seed = 1; seed <= 4; ++seed) {
      cfg.seed = seed;
      const RenderResult r = render_scene(fixture().pool, fixture().scene, cfg);
      EXPECT_EQ(r.stats.counters.nonfinite_samples, 0u);
      for (int y = 0; y < cfg.height; ++y)
        for (int x = 0; x < cfg.width; ++x) merged.at(x, y).merge(r.film.at(x, y));
    }
    return merged;
  }();
  return film;
}

dvec3 image_mean(const RgbImage& img) {
  dvec3 m(0.0);
  for (size_t i = 0; i < img.rgb.size(); i += 3) m += dvec3(img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]);
  return m / double(img.rgb.size() / 3);
}

// 1. The image mean. Our mean's standard error over 250,000 pixels at 4 spp
// is ~0.06-0.07% of the mean here (printed below; an upper bound for the
// stratified default sampler); the reference's, at 2048 spp with about the
// same per-sample variance, is ~0.003%. The measured deviation is at most
// 0.05%. The bound is 4 combined standard errors (~0.25-0.3%): a bias of a
// few tenths of a percent fails.
/// Checks the image mean of `film` against the reference, channel by channel.
void expect_mean_matches_reference(const Film& film, const char* name) {
  const dvec3 ref_mean = image_mean(fixture().ref);
  const dvec3 mean = film.mean_rgb();
  dvec3 var(0.0), var_ref(0.0);
  for (const FilmPixel& p : film.pixels())
    for (int c = 0; c < 3; ++c) {
      var[c] += p.variance_of_mean(c);
      var_ref[c] += p.sample_variance(c) / kReferenceSpp;
    }
  const double n = double(film.pixels().size());
  for (int c = 0; c < 3; ++c) {
    const double se = std::sqrt(var[c]) / n;  // an upper bound for stratified samples
    const double se_ref = std::sqrt(var_ref[c]) / n;
    const double tol = 4.0 * std::sqrt(se * se + se_ref * se_ref) / ref_mean[c];
    std::printf("%s channel %d: ours %.6f ref %.6f (%+.3f%%), standard error %.3f%% (ref %.4f%%), bound %.3f%%\n", name,
                c, mean[c], ref_mean[c], 100.0 * (mean[c] / ref_mean[c] - 1.0), 100.0 * se / ref_mean[c],
                100.0 * se_ref / ref_mean[c], 100.0 * tol);
    EXPECT_NEAR(mean[c] / ref_mean[c], 1.0, tol) << name << " channel " << c;
    EXPECT_GT(se, 0.0) << name << " channel " << c << ": no variance estimate, so no bound";
    EXPECT_LT(tol, 0.005) << "the bound would not be a sharp test";
  }
}

TEST(Reference, ImageMeanMatchesMitsubaWithinFourStandardErrors) {
  const RgbImage& ref = fixture().ref;
  ASSERT_EQ(ref.width, 500);
  ASSERT_EQ(ref.height, 500);
  // The reference file matches the mean recorded beside it (cornell-bunny-500-d10.json).
  const dvec3 ref_mean = image_mean(ref);
  EXPECT_NEAR(ref_mean.x, 0.369638, 1e-5);
  EXPECT_NEAR(ref_mean.y, 0.238714, 1e-5);
  EXPECT_NEAR(ref_mean.z, 0.069629, 1e-5);
  expect_mean_matches_reference(default_render(), "halton-owen 2x2");
}

// 2. Per-pixel errors against our own variance estimate, with i.i.d.
// samples (iid_render: its per-pixel sample variance s² is an unbiased
// estimate of the variance of one sample, so s²/n is unbiased for the
// variance of the pixel mean; with pixel strata or a QMC sampler the error
// is smaller than s²/n — the ratio below came out ~0.7 with 2x2 strata —
// and the check would test nothing).
//
// Per pixel i, with true value μᵢ: our mean x̄ᵢ has E[(x̄ᵢ − μᵢ)²] = σᵢ²/n,
// estimated without bias by vᵢ = sᵢ²/n. The reference rᵢ = μᵢ + εᵢ has its
// own noise, Var(εᵢ) ≈ σᵢ²/2048 for a path tracer of similar per-sample
// variance (4/2048 ≈ 1/500 of ours: small, but included), estimated by
// sᵢ²/2048. For unbiased renderers of the same scene
//   E[aᵢ] = E[bᵢ],  aᵢ = (x̄ᵢ − rᵢ)²,  bᵢ = vᵢ + sᵢ²/2048,
// and a systematic difference adds its square to aᵢ only. Hence
//   R = Σᵢ wᵢ aᵢ / Σᵢ wᵢ bᵢ
// has expectation 1 (to first order) for any weights wᵢ that do not depend
// on our samples. Why weights, and why not the mean of aᵢ/bᵢ:
//  - aᵢ/bᵢ per pixel is not centred on 1: with 4 samples bᵢ is very noisy
//    and often 0 (for Gaussian samples aᵢ/bᵢ is a t² with 3 degrees of
//    freedom, mean 3).
//  - With wᵢ = 1 the sums are dominated by ~100 pixels on the light's edge
//    (radiance 17 vs ~0.3: 92% of the spread from 0.04% of the pixels), and
//    R fluctuates by ±8% from seed to seed.
//  - wᵢ = 1/(rᵢ + 0.05)² (a relative error; 0.05 ≈ 1/5 of the mean, so
//    near-black pixels do not dominate) depends on the reference only and
//    brings the spread down to ±0.5-0.9%.
// The standard error comes from the data (delta method over independent
// pixels): se(R)² ≈ Σᵢ wᵢ²(aᵢ − R·bᵢ)² / (Σᵢ wᵢbᵢ)².
//
// Bound: R in [0.8, 1.25] (errors 25% beyond our variance claim, or a
// variance estimate 20% too large, fail) and |R − 1| < 6 se(R) (~3-5% here,
// so this one decides; 6 rather than 3 because se itself is estimated from
// heavy-tailed terms). Across seeds R was 0.992-1.005. A reference shifted
// by one pixel must fail, which shows the statistic has power.
struct ErrorRatio {
  double ratio, se;
};

ErrorRatio error_ratio(const Film& film, const RgbImage& ref, int c, int shift_x = 0) {
  double wa = 0.0, wb = 0.0;
  std::vector<double> wa_i, wb_i;
  for (int y = 0; y < film.height(); ++y) {
    for (int x = 0; x < film.width(); ++x) {
      const FilmPixel& p = film.at(x, y);
      const int rx = std::clamp(x + shift_x, 0, ref.width - 1);
      const double r = ref.rgb[3 * (size_t(y) * size_t(ref.width) + size_t(rx)) + size_t(c)];
      const double w = 1.0 / ((r + 0.05) * (r + 0.05));
      const double d = p.mean(c) - r;
      const double a = w * d * d;
      const double b = w * (p.variance_of_mean(c) + p.sample_variance(c) / kReferenceSpp);
      wa_i.push_back(a);
      wb_i.push_back(b);
      wa += a;
      wb += b;
    }
  }
  const double ratio = wa / wb;
  double dev = 0.0;
  for (size_t i = 0; i < wa_i.size(); ++i) dev += (wa_i[i] - ratio * wb_i[i]) * (wa_i[i] - ratio * wb_i[i]);
  return {ratio, std::sqrt(dev) / wb};
}

// (Also checks this film's mean, so ctest, which runs each test in its own
// process, renders each film once.)
TEST(Reference, PerPixelErrorsMatchOurVarianceEstimate) {
  const RgbImage& ref = fixture().ref;
  const Film& film = iid_render();
  ASSERT_EQ(ref.width, film.width());
  ASSERT_EQ(ref.height, film.height());
  for (const FilmPixel& p : film.pixels()) ASSERT_EQ(p.n, 4u);
  expect_mean_matches_reference(film, "independent 4x1");
  for (int c = 0; c < 3; ++c) {
    const ErrorRatio e = error_ratio(film, ref, c);
    std::printf("channel %d: weighted sum (ours-ref)^2 / sum variance = %.4f, standard error %.4f\n", c, e.ratio, e.se);
    EXPECT_GT(e.ratio, 0.8) << "channel " << c << ": errors smaller than our variance claims";
    EXPECT_LT(e.ratio, 1.25) << "channel " << c << ": errors larger than our variance explains (bias?)";
    EXPECT_LT(std::abs(e.ratio - 1.0), 6.0 * e.se) << "channel " << c;
    EXPECT_LT(e.se, 0.03) << "channel " << c << ": the statistic is too noisy to test anything";
    // Power: the same comparison against the reference moved by one pixel fails.
    EXPECT_GT(error_ratio(film, ref, c, 1).ratio, 1.25) << "channel " << c;
  }
}

}  // namespace
}  // namespace tessera
