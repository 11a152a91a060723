// The rank model on cases with known schedules: it reduces to the thread
// queue when the link is free, the gather and tile-size limits bind where
// they must, and rank 0's threads render whole tiles.
#include "lab/rank_model.h"
#include "lab/schedule_sim.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace tessera {
namespace {

std::vector<TileShape> shapes(size_t n, int size) { return std::vector<TileShape>(n, TileShape{size * size, size}); }

TEST(RankModel, WithAFreeLinkOneThreadPerRankIsTheThreadQueue) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> cost(0.01, 0.2);
  std::vector<double> costs(97);
  for (double& c : costs) c = cost(rng);
  for (const int ranks : {1, 2, 3, 8}) {
    const RankProjection p = project_ranks(costs, shapes(costs.size(), 16), ranks, 1, LinkCost{}, 0.001);
    EXPECT_DOUBLE_EQ(p.seconds, simulate_dynamic_queue(costs, ranks, 0.001).makespan) << ranks << " ranks";
    EXPECT_DOUBLE_EQ(p.gather_bound, 0.0);
  }
  // One rank of T threads is the T-thread queue.
  const RankProjection one = project_ranks(costs, shapes(costs.size(), 16), 1, 4, LinkCost{}, 0.0);
  EXPECT_DOUBLE_EQ(one.seconds, simulate_dynamic_queue(costs, 4, 0.0).makespan);
  EXPECT_EQ(one.remote_tiles, 0u);
}

TEST(RankModel, ASlowLinkMakesRankZerosGatherTheLimit) {
  const std::vector<double> costs(400, 0.01);
  // 256 pixels × 1000 bytes at 1 MB/s: 0.256 s a tile on the wire, 25× its render.
  const LinkCost slow{0.0, 1e6, 1000.0};
  const RankProjection p = project_ranks(costs, shapes(costs.size(), 16), 8, 1, slow, 0.0);
  EXPECT_EQ(p.limit(), "gather");
  EXPECT_GT(p.gather_busy, 0.95);
  // Rank 0's thread renders most tiles while the gather is saturated; the
  // tiles the other ranks hold wait behind it, so the frame ends far from
  // the work's share and later than rank 0 alone (4 s) would have.
  EXPECT_GT(p.seconds, 4.0);
  EXPECT_GT(p.seconds, 8 * p.work_bound);
  EXPECT_LT(p.remote_tiles, 40u);
  // A fast link leaves the work as the limit.
  const RankProjection fast = project_ranks(costs, shapes(costs.size(), 16), 8, 1, LinkCost{1e-6, 1e10, 100.0}, 0.0);
  EXPECT_EQ(fast.limit(), "work");
  EXPECT_NEAR(fast.seconds, 400 * 0.01 / 8, 0.011);
}

TEST(RankModel, RemoteRanksSplitATilesRowsAndRankZeroDoesNot) {
  // One expensive tile of 32 rows among cheap ones, 64 ranks × 16 threads.
  std::vector<double> costs(200, 0.001);
  costs[0] = 1.6;
  const RankProjection p = project_ranks(costs, shapes(costs.size(), 32), 64, 16, LinkCost{}, 0.0);
  // Tile 0 goes first, to one of rank 0's threads, which renders it whole.
  EXPECT_TRUE(p.ends_on_rank0);
  EXPECT_DOUBLE_EQ(p.seconds, 1.6);
  EXPECT_DOUBLE_EQ(p.tile_bound, 1.6 / 16);
  EXPECT_EQ(p.limit(), "rank 0 tiles");
  // With the expensive tile last, a remote rank is free first and splits it 16 ways.
  std::swap(costs[0], costs[199]);
  const RankProjection q = project_ranks(costs, shapes(costs.size(), 32), 64, 16, LinkCost{}, 0.0);
  EXPECT_FALSE(q.ends_on_rank0);
  EXPECT_NEAR(q.seconds, 1.6 / 16 + 0.001, 0.002);
  EXPECT_EQ(q.limit(), "tile size");
}

TEST(RankModel, ATileThatMovesCostsTwoLatenciesAndItsBytes) {
  const LinkCost link{1e-5, 1e9, 100.0};
  EXPECT_DOUBLE_EQ(link.tile_seconds(TileShape{1024, 32}), 2e-5 + 1024 * 100.0 / 1e9);
  EXPECT_DOUBLE_EQ(LinkCost{}.tile_seconds(TileShape{1024, 32}), 0.0);  // unmeasured: free, never NaN
}

}  // namespace
}  // namespace tessera
