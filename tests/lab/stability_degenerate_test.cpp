// Degenerate triangles injected in view are dropped at load, counted and
// warned about, and the image is bit-identical to the clean scene's; finite
// degenerates handed to the BVH directly are never hit either.
#include "support/stability_report.h"
#include "lab/stability_scenes.h"
#include "support/test_scenes.h"

namespace tessera::stability {
namespace {

TEST(StabilityDegenerate, InjectedTrianglesChangeNothing) {
  CornellSettings s;
  s.scene_dir = test::source_path("scenes");
  s.size = 40;
  s.spp = 3;
  const CornellBase base = cornell_base(s);
  const DegenerateResult r = degenerate_cornell(base);
  report(r.row());
  EXPECT_EQ(r.injected, 7u);
  EXPECT_EQ(r.dropped, r.injected);
  EXPECT_TRUE(r.warned);
  EXPECT_TRUE(r.identical);
  EXPECT_TRUE(r.raw_identical);
  EXPECT_EQ(r.nonfinite, 0u);
}

// The loader's test is exact: a nearly-collinear but non-degenerate sliver is
// kept, an exactly collinear one is dropped even when FMA contraction of a
// float cross product would make it look non-zero.
TEST(StabilityDegenerate, LoaderDropsExactlyTheDegenerateOnes) {
  test::GltfBuilder b;
  const int m = b.material(vec3(0.5f));
  const std::vector<vec3> p = {{-0.2f, -0.2f, 0.4f}, {0.2f, 0.2f, 0.4f}, {0.0f, 0.0f, 0.4f},  // collinear
                               {0.0f, 1e-7f, 0.4f}};                                           // sliver apex
  b.node(b.mesh(p, {0, 1, 2, 0, 1, 3}, m));
  const Scene scene = b.load();
  EXPECT_EQ(scene.dropped_triangles, 1u);
  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].triangle_count(), 1u);
}

}  // namespace
}  // namespace tessera::stability
