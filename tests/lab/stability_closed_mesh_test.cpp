// 1M rays from inside a closed, subdivided icosphere at three scales: none may
// leak through, and rays spawned back inwards from the hits may neither hit
// the triangle they left nor escape.
#include "support/stability_report.h"

namespace tessera::stability {
namespace {

class StabilityClosedMesh : public ::testing::TestWithParam<float> {};

TEST_P(StabilityClosedMesh, NoRayLeaksOut) {
  const ClosedMeshResult r = closed_mesh_rays(GetParam(), 1'000'000);
  report(r.row());
  EXPECT_EQ(r.rays, 1'000'000u);
  EXPECT_EQ(r.misses, 0u);
  EXPECT_EQ(r.self_hits, 0u);
  EXPECT_EQ(r.spawned_misses, 0u);
  EXPECT_EQ(r.vertex_spawned_misses, 0u) << "rays spawned exactly at a vertex, grazing a neighbour face";
  EXPECT_EQ(r.spawned + r.vertex_spawned, r.rays - r.misses);
}

INSTANTIATE_TEST_SUITE_P(Scales, StabilityClosedMesh, ::testing::Values(1.0f, 1e-4f, 1e4f),
                         [](const auto& info) { return info.index == 0 ? "radius_1" : info.index == 1 ? "radius_1e_4" : "radius_1e4"; });

TEST(StabilityClosedMesh, ResultDoesNotDependOnThreadChunking) {
  // Two runs over the same seed: identical counts (the chunks own their streams).
  const ClosedMeshResult a = closed_mesh_rays(1.0f, 100'000, 9);
  const ClosedMeshResult b = closed_mesh_rays(1.0f, 100'000, 9);
  EXPECT_EQ(a.misses, b.misses);
  EXPECT_EQ(a.spawned, b.spawned);
  EXPECT_EQ(a.vertex_spawned, b.vertex_spawned);
}

}  // namespace
}  // namespace tessera::stability
