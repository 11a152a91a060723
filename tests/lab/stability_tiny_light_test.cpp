// A light 1e-4 the size of the scene's with 1e8 times its radiance (the same
// power): the image must match the plain light's within 1%, and a 1e-2-size
// light's (physically the same point source) within 0.25%, with no
// non-finite sample and no clamp.
#include "support/stability_report.h"
#include "lab/stability_scenes.h"
#include "lights/area_lights.h"
#include "support/test_scenes.h"

namespace tessera::stability {
namespace {

TEST(StabilityTinyLight, MatchesThePlainLight) {
  CornellSettings s;
  s.scene_dir = test::source_path("scenes");
  ASSERT_EQ(s.config().clamp, 0.0f);
  const TinyLightResult r = tiny_light(s, 1e-4f);
  report(r.row());
  EXPECT_LE(r.diff, 0.01);
  EXPECT_LE(r.diff_small, 0.0025);
  EXPECT_EQ(r.nonfinite, 0u);
  EXPECT_LT(r.masked_fraction, 0.05);
}

TEST(StabilityTinyLight, ShrinkKeepsThePower) {
  Scene s = cornell_bunny(test::source_path("scenes"));
  const int li = light_instance(s);
  ASSERT_GE(li, 0);
  const AreaLights before(s);
  shrink_light(s, li, 1e-4f);
  const AreaLights after(s);
  EXPECT_NEAR(after.total_power() / before.total_power(), 1.0, 1e-3);
}

}  // namespace
}  // namespace tessera::stability
