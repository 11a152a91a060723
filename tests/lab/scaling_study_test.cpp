// The scaling study on a small render: images compared bit for bit across
// thread counts and tile layouts, the projection consistent with the
// simulator, and the model checked against the measured run.
#include "io/gltf_loader.h"
#include "lab/scaling_study.h"
#include "lab/schedule_sim.h"
#include "support/cornell_bunny.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

namespace tessera {
namespace {

RenderConfig small_config() {
  RenderConfig c;
  c.width = 48;
  c.height = 40;
  c.max_depth = 2;
  c.spp = {2, 1};
  c.tile_size = 8;
  return c;
}

TEST(ScalingStudy, ThreadCountsGiveIdenticalImagesAndAProjection) {
  ArenaPool pool;
  const ScalingReport r = run_scaling(pool, test::cornell_bunny(), small_config(), {1, 2, 3}, {1, 4, 64}, 1);
  ASSERT_EQ(r.runs.size(), 3u);
  EXPECT_TRUE(r.all_identical);
  for (const ScalingRun& run : r.runs) {
    EXPECT_TRUE(run.difference.identical) << run.threads << ": " << run.difference.reason;
    EXPECT_EQ(run.busy.size(), size_t(run.threads));
    size_t tiles = 0;
    for (const size_t t : run.tiles) tiles += t;
    EXPECT_EQ(tiles, 30u);  // 6 x 5 tiles of 8 px
    EXPECT_EQ(run.tile_costs.size(), 30u);
    EXPECT_GE(run.imbalance, 1.0);
    EXPECT_GT(run.mrays_per_second, 0.0);
    EXPECT_GT(run.cpu_cores, 0.0);
  }
  EXPECT_DOUBLE_EQ(r.runs[0].speedup, 1.0);
  EXPECT_EQ(r.tile_count, 30u);
  ASSERT_EQ(r.projection.size(), 3u);
  // 64 threads, 30 tiles: at most 30 busy, so efficiency <= 30/64.
  EXPECT_LE(r.projection[2].greedy_efficiency, 30.0 / 64.0 + 1e-12);
  EXPECT_EQ(r.projection[2].tiles_min, 0u);
  EXPECT_EQ(r.projection[2].tiles_max, 1u);
  // One projected thread is the sum of the baseline's tile costs (+ overhead).
  double sum = 0.0;
  for (const double c : r.runs[0].tile_costs) sum += c + r.overhead.per_tile;
  EXPECT_NEAR(r.projection[0].greedy_seconds, r.overhead.startup + sum, 1e-12);
  EXPECT_NEAR(r.projection[0].greedy_efficiency, 1.0, 1e-12);
  for (const ProjectionRow& p : r.projection) EXPECT_LE(p.bound_seconds, p.lpt_seconds + 1e-15);
  // Model checks for every measured count but the baseline.
  ASSERT_EQ(r.checks.size(), 2u);
  EXPECT_EQ(r.checks[0].threads, 2);
  EXPECT_GT(r.checks[0].predicted, 0.0);
  EXPECT_GT(r.overhead.per_tile, 0.0);
}

TEST(ScalingStudy, TileLayoutsDoNotChangeTheImage) {
  ArenaPool pool;
  RenderConfig c = small_config();
  c.threads = 2;
  const auto runs = compare_tile_layouts(pool, test::cornell_bunny(), c, {8, 13}, {TileOrder::RowMajor, TileOrder::Morton, TileOrder::Spiral},
                                         {16}, 1);
  ASSERT_EQ(runs.size(), 6u);
  for (const TileLayoutRun& r : runs) {
    EXPECT_TRUE(r.difference.identical) << r.tile_size << " " << tile_order_name(r.order) << ": " << r.difference.reason;
    EXPECT_EQ(r.tiles, r.tile_size == 8 ? 30u : 16u);
    ASSERT_EQ(r.projection.size(), 1u);
    ASSERT_EQ(r.projection_same_costs.size(), 1u);
  }
  // The first order of each size replays its own costs: the same projection.
  EXPECT_DOUBLE_EQ(runs[0].projection_same_costs[0].greedy_seconds, runs[0].projection[0].greedy_seconds);
  EXPECT_DOUBLE_EQ(runs[3].projection_same_costs[0].greedy_seconds, runs[3].projection[0].greedy_seconds);
}

TEST(ScalingStudy, DoublingUpTo) {
  EXPECT_EQ(doubling_up_to(1), (std::vector<int>{1}));
  EXPECT_EQ(doubling_up_to(2), (std::vector<int>{1, 2}));
  EXPECT_EQ(doubling_up_to(6), (std::vector<int>{1, 2, 4, 6}));
  EXPECT_EQ(doubling_up_to(256).back(), 256);
}

}  // namespace
}  // namespace tessera

namespace tessera {
namespace {

TEST(ModelCheck, AdjustsThePredictionByTheCoreShareEachThreadGot) {
  ModelCheck m;
  m.threads = 2;
  m.measured = 40.0;
  m.predicted = 6.0;
  m.cores_got = 0.5;  // each thread ran a quarter of the time
  EXPECT_DOUBLE_EQ(m.predicted_adjusted(), 24.0);
  EXPECT_DOUBLE_EQ(m.error_adjusted(), 24.0 / 40.0 - 1.0);
  m.cores_got = 2.0;  // a core each: no stretch
  EXPECT_DOUBLE_EQ(m.predicted_adjusted(), 6.0);
  m.cores_got = 2.2;  // more than a core each cannot be: still none
  EXPECT_DOUBLE_EQ(m.predicted_adjusted(), 6.0);
}

}  // namespace
}  // namespace tessera
