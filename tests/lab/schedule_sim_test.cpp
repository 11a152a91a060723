// The dynamic-queue and LPT simulations on cases with known makespans.
#include "lab/schedule_sim.h"

#include <gtest/gtest.h>

#include <vector>

namespace tessera {
namespace {

TEST(ScheduleSim, EqualTilesOnKThreadsGiveTheExactMakespan) {
  for (const int k : {1, 2, 3, 8, 64}) {
    for (const int m : {1, 5}) {
      const std::vector<double> costs(size_t(k * m), 0.25);
      const SimulatedSchedule s = simulate_dynamic_queue(costs, k, 0.0);
      EXPECT_DOUBLE_EQ(s.makespan, m * 0.25) << k << " threads, " << m << " tiles each";
      for (const size_t t : s.tiles) EXPECT_EQ(t, size_t(m));
      EXPECT_DOUBLE_EQ(s.efficiency(), 1.0);
      // The per-tile overhead adds to every tile.
      EXPECT_DOUBLE_EQ(simulate_dynamic_queue(costs, k, 0.125).makespan, m * 0.375);
    }
  }
}

TEST(ScheduleSim, OneExtraTileCostsAWholeTile) {
  const std::vector<double> costs(9, 1.0);  // 9 tiles on 4 threads: 3 rounds, the last with one tile
  const SimulatedSchedule s = simulate_dynamic_queue(costs, 4);
  EXPECT_DOUBLE_EQ(s.makespan, 3.0);
  EXPECT_DOUBLE_EQ(s.efficiency(), 9.0 / 12.0);
}

TEST(ScheduleSim, ListOrderMattersAndLptFixesIt) {
  // In list order the 3-second tile starts last, at t = 1, and ends at 4;
  // LPT starts it first: 3, the optimum (= the lower bound).
  const std::vector<double> costs{1.0, 1.0, 1.0, 3.0};
  EXPECT_DOUBLE_EQ(simulate_dynamic_queue(costs, 2).makespan, 4.0);
  EXPECT_DOUBLE_EQ(simulate_lpt(costs, 2).makespan, 3.0);
  EXPECT_DOUBLE_EQ(makespan_lower_bound(costs, 2), 3.0);
  // Expensive first in the list is what LPT does anyway.
  EXPECT_DOUBLE_EQ(simulate_dynamic_queue(std::vector<double>{3.0, 1.0, 1.0, 1.0}, 2).makespan, 3.0);
}

TEST(ScheduleSim, GreedyAssignsTheNextTileToTheFirstFreeThread) {
  const SimulatedSchedule s = simulate_dynamic_queue(std::vector<double>{2.0, 1.0, 1.0, 1.0}, 2);
  // t0 takes 2; t1 takes 1, frees at 1, takes 1, frees at 2; tie at 2 → t0 (lower index).
  EXPECT_DOUBLE_EQ(s.makespan, 3.0);
  EXPECT_EQ(s.tiles[0], 2u);
  EXPECT_EQ(s.tiles[1], 2u);
  EXPECT_DOUBLE_EQ(s.busy[0], 3.0);
  EXPECT_DOUBLE_EQ(s.busy[1], 2.0);
}

TEST(ScheduleSim, MoreThreadsThanTilesIsBoundByTheLargestTile) {
  const std::vector<double> costs{0.5, 2.0, 1.0};
  const SimulatedSchedule s = simulate_dynamic_queue(costs, 16);
  EXPECT_DOUBLE_EQ(s.makespan, 2.0);
  EXPECT_DOUBLE_EQ(makespan_lower_bound(costs, 16), 2.0);
  EXPECT_NEAR(s.efficiency(), 3.5 / (16 * 2.0), 1e-15);
}

TEST(ScheduleSim, OneThreadRunsEverythingInSequence) {
  const std::vector<double> costs{0.5, 2.0, 1.0};
  EXPECT_DOUBLE_EQ(simulate_dynamic_queue(costs, 1, 0.1).makespan, 3.5 + 0.3);
  EXPECT_THROW((void)simulate_dynamic_queue(costs, 0), std::invalid_argument);
}

}  // namespace
}  // namespace tessera
