// cornell-bunny (camera included) translated far from the origin and scaled
// to extremes, through the real loader: with the loader's rebase (the
// default) a translated scene renders the original image pixel for pixel;
// without it, and scaled, the image mean must stay within 1% of the
// original's, so the float pipeline's own limit stays measured; never a
// non-finite sample.
#include "support/stability_report.h"
#include "lab/stability_scenes.h"
#include "support/test_scenes.h"

#include <cmath>
#include <iostream>

namespace tessera::stability {
namespace {

class StabilityPlacement : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    CornellSettings s;
    s.scene_dir = test::source_path("scenes");
    base_ = new CornellBase(cornell_base(s));
  }
  static void TearDownTestSuite() {
    delete base_;
    base_ = nullptr;
  }
  static const CornellBase& base() { return *base_; }

 private:
  static inline CornellBase* base_ = nullptr;
};

/// Within 1% of the original's mean, with no non-finite sample.
void expect_same_image(const PlacementResult& r) {
  report(r.row());
  EXPECT_LE(r.diff, 0.01) << r.what;
  EXPECT_EQ(r.nonfinite, 0u) << r.what;
}

/// Mean absolute pixel difference of `img` to the base image, over the
/// base's mean value.
double pixel_rel_diff(const Film& img, const Film& ref) {
  const std::vector<float> a = img.rgb(), b = ref.rgb();
  double diff = 0.0, sum = 0.0;
  for (size_t i = 0; i < b.size(); ++i) {
    diff += std::abs(double(a[i]) - double(b[i]));
    sum += std::abs(double(b[i]));
  }
  return diff / sum;
}

/// cornell-bunny translated by (f, f, f) and loaded with `opt`, rendered as the base was.
RenderOutcome translated_render(const CornellBase& base, double f, const LoadOptions& opt) {
  GltfDocument doc = cornell_bunny_document(base.settings.scene_dir);
  doc.wrap_roots(glm::translate(dmat4(1.0), dvec3(f)));
  return render(doc.load(opt), base.settings.config());
}

TEST_F(StabilityPlacement, TranslatedWithRebase) {
  // The rebase subtracts the offset in double before anything is made float,
  // so the image is the untranslated one pixel for pixel, however far the
  // scene is; without it a float mean is off by 28.9% at 1e6, while at 1e5
  // it is off by only 0.08%, so a mean within 1% would not see a rebase that
  // does nothing.
  for (double f : {1e3, 1e5, 1e6, 1e7, 1e8}) {
    const RenderOutcome o = translated_render(base(), f, LoadOptions{});
    const double d = pixel_rel_diff(o.film, base().outcome.film);
    std::cout << "[ figure   ] rebased, translated by " << f << ": mean pixel difference " << d << std::endl;
    EXPECT_LT(d, 1e-5) << "translated by " << f;
    EXPECT_EQ(o.nonfinite(), 0u) << "translated by " << f;
  }
  // The same comparison tells the unrebased image at 1e6 apart.
  LoadOptions off;
  off.rebase = false;
  const double d_off = pixel_rel_diff(translated_render(base(), 1e6, off).film, base().outcome.film);
  std::cout << "[ figure   ] not rebased, translated by 1e6: mean pixel difference " << d_off << std::endl;
  EXPECT_GT(d_off, 1e-2);
}

TEST_F(StabilityPlacement, TranslatedWithoutRebase) {
  for (double f : {1e3, 1e4, 1e5}) expect_same_image(translated_cornell(base(), f, false));
}

TEST_F(StabilityPlacement, Scaled) {
  for (double f : {1e-4, 1e-3, 1e3, 1e4}) expect_same_image(scaled_cornell(base(), f));
}

TEST_F(StabilityPlacement, RebaseMovesAFarSceneAroundItsCentreOnly) {
  GltfDocument doc = cornell_bunny_document(test::source_path("scenes"));
  const Scene untouched = doc.load();
  EXPECT_EQ(untouched.origin_in_file, dvec3(0.0));
  EXPECT_TRUE(untouched.instances[0].identity) << "a scene around its origin keeps identity instances";
  doc.wrap_roots(glm::translate(dmat4(1.0), dvec3(1e5, -2e5, 3e5)));
  const Scene far = doc.load();
  EXPECT_NEAR(far.origin_in_file.x, 1e5, 1.0);
  EXPECT_NEAR(far.origin_in_file.y, -2e5, 1.0);
  EXPECT_NEAR(far.origin_in_file.z, 3e5, 1.0);
  // The camera keeps its place relative to the scene, (0, 0, 3.5) from the
  // box's centre, and the walls (placed by the translation alone) are
  // identity instances again: the rebase undoes the offset exactly.
  ASSERT_EQ(far.cameras.size(), 1u);
  EXPECT_NEAR(far.cameras[0].to_world[3].x, 0.0f, 1e-6f);
  EXPECT_NEAR(far.cameras[0].to_world[3].y, 0.0f, 1e-6f);
  EXPECT_NEAR(far.cameras[0].to_world[3].z, 3.5f, 1e-6f);
  EXPECT_TRUE(far.instances[0].identity);
  bool warned = false;
  for (const std::string& w : far.warnings) warned |= w.find("far from its origin") != std::string::npos;
  EXPECT_TRUE(warned);
  LoadOptions off;
  off.rebase = false;
  EXPECT_EQ(doc.load(off).origin_in_file, dvec3(0.0));
}

}  // namespace
}  // namespace tessera::stability
