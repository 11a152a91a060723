// 1M rays from inside a closed, subdivided icosphere at three scales: none may
// leak through, and rays spawned back inwards from the hits may neither hit
// the triangle they left nor escape.
#include "support/stability_report.h"

#include <tbb/global_control.h>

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
  // The same seed on one thread (the process may use no TBB worker, so the
  // 2-slot arena runs every chunk in order on the calling thread) and on two:
  // identical counts and the same primitives hit (the chunks own their
  // streams; the counts alone hardly depend on the streams).
  const auto run = [] { return closed_mesh_rays(1.0f, 100'000, 9); };
  const ClosedMeshResult two = run();
  ClosedMeshResult one;
  {
    const tbb::global_control serial(tbb::global_control::max_allowed_parallelism, 1);
    one = run();
  }
  EXPECT_EQ(one.rays, two.rays);
  EXPECT_EQ(one.misses, two.misses);
  EXPECT_EQ(one.spawned, two.spawned);
  EXPECT_EQ(one.spawned_misses, two.spawned_misses);
  EXPECT_EQ(one.self_hits, two.self_hits);
  EXPECT_EQ(one.vertex_spawned, two.vertex_spawned);
  EXPECT_EQ(one.vertex_spawned_misses, two.vertex_spawned_misses);
  EXPECT_EQ(one.prim_sum, two.prim_sum);
}

}  // namespace
}  // namespace tessera::stability
