// The optional firefly clamp: off by default (no sample changed, no warning),
// and when on every sample's largest channel is at most the clamp and the
// stats say it is on.
#include "scheduler/render_scene.h"
#include "lab/stability_format.h"
#include "support/stability_report.h"
#include "lab/stability_scenes.h"
#include "support/test_scenes.h"

namespace tessera::stability {
namespace {

bool clamp_warned(const RenderStats& st) {
  for (const std::string& w : st.warnings)
    if (w.find("clamp") != std::string::npos) return true;
  return false;
}

TEST(StabilityClamp, OffByDefault) {
  EXPECT_EQ(RenderConfig().clamp, 0.0f);
  CornellSettings s;
  s.scene_dir = test::source_path("scenes");
  s.size = 24;
  s.spp = 2;
  const RenderOutcome o = render(cornell_bunny(s.scene_dir), s.config());
  EXPECT_FALSE(clamp_warned(o.stats));
  double brightest = 0.0;
  for (const FilmPixel& p : o.film.pixels()) brightest = std::max(brightest, p.mean(0));
  EXPECT_GT(brightest, 10.0) << "the light (radiance 17) is seen unclamped";
}

TEST(StabilityClamp, BoundsEverySampleAndIsReported) {
  CornellSettings s;
  s.scene_dir = test::source_path("scenes");
  s.size = 24;
  s.spp = 2;
  RenderConfig cfg = s.config();
  cfg.clamp = 1.0f;
  const RenderOutcome o = render(cornell_bunny(s.scene_dir), cfg);
  EXPECT_TRUE(clamp_warned(o.stats));
  EXPECT_EQ(o.nonfinite(), 0u);
  double brightest = 0.0;
  for (const FilmPixel& p : o.film.pixels())
    for (int c = 0; c < 3; ++c) {
      brightest = std::max(brightest, p.mean(c));
      // A sample is scaled as a whole: its largest channel becomes ≤ 1, so
      // the sum of squares of any channel is ≤ n.
      EXPECT_LE(p.sum_sq[c], double(p.n) * (1.0 + 1e-6));
    }
  EXPECT_LE(brightest, 1.0 + 1e-6);
  EXPECT_GT(brightest, 0.9) << "the light's pixels are clamped to 1, not darkened";
  Row row{"clamp 1 on cornell-bunny", "every sample ≤ 1, reported in warnings",
          "brightest pixel mean " + num(brightest, 6), brightest <= 1.0 + 1e-6};
  report(row);
}

}  // namespace
}  // namespace tessera::stability
