// Extreme cameras: inside a mesh, and 1e6 away from the scene.
#include "support/stability_report.h"
#include "support/test_scenes.h"

namespace tessera::stability {
namespace {

CornellSettings settings() {
  CornellSettings s;
  s.scene_dir = test::source_path("scenes");
  return s;
}

TEST(StabilityCamera, InsideAMesh) {
  const CameraResult r = camera_inside_mesh(settings());
  report(r.row());
  EXPECT_TRUE(r.finite);
  EXPECT_EQ(r.nonfinite, 0u);
  // Inside the closed bunny almost no light arrives (its scan has small holes).
  EXPECT_LT(r.mean, 0.01);
}

TEST(StabilityCamera, FarAway) {
  const CameraResult r = camera_far_away(settings(), 1e6);
  report(r.row());
  EXPECT_TRUE(r.finite);
  EXPECT_EQ(r.nonfinite, 0u);
  // From 1e6 away through a 2.4-unit-wide view the image is the orthographic one.
  EXPECT_LE(rel_diff(r.mean, r.reference), 0.01);
}

}  // namespace
}  // namespace tessera::stability
