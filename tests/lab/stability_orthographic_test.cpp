// An orthographic camera looking straight down −z: every primary ray is
// axis-parallel (1/d = ±inf on two axes, origins on slab planes at the
// image border). It must render what a twin tilted by 1e-4 rad renders, at
// the same traversal cost.
#include "core/denormals.h"
#include "support/stability_report.h"
#include "support/test_scenes.h"

#include <xmmintrin.h>

namespace tessera::stability {
namespace {

TEST(StabilityOrthographic, AxisParallelRaysMatchATiltedTwin) {
  CornellSettings s;
  s.scene_dir = test::source_path("scenes");
  const OrthoResult r = orthographic_cornell(s);
  report(r.row());
  EXPECT_LE(r.diff, 0.01);
  EXPECT_EQ(r.nonfinite, 0u);
  EXPECT_GT(r.mean, 0.05) << "the box is in view";
  // No stall: the same number of box tests per primary ray, give or take.
  EXPECT_LE(r.box_tests_per_ray, 1.25 * r.twin_box_tests_per_ray);
  EXPECT_GE(r.box_tests_per_ray, 0.8 * r.twin_box_tests_per_ray);
}

// Render threads run tiles under DenormalsOff: denormal results flush to 0
// (no microcode slow path), and the thread's previous mode comes back.
TEST(StabilityDenormals, FlushedInsideRestoredAfter) {
  volatile float tiny = 1e-20f;  // tiny² = 1e-40 is a denormal
  const unsigned before = _mm_getcsr();
  {
    const DenormalsOff off;
    EXPECT_EQ(_mm_getcsr() & 0x8040u, 0x8040u);
    EXPECT_EQ(tiny * tiny, 0.0f) << "a denormal result is flushed";
  }
  EXPECT_EQ(_mm_getcsr(), before);
  if ((before & 0x8040u) == 0) {
    EXPECT_GT(tiny * tiny, 0.0f) << "the test thread keeps denormals";
  }
}

}  // namespace
}  // namespace tessera::stability
