#include "scheduler/work_progress.h"

#include <gtest/gtest.h>

namespace tessera {
namespace {

RenderConfig one_spp() {
  RenderConfig c;
  c.spp = {1, 1};
  return c;
}

TEST(WorkProgress, OnePassIsItsTilesDone) {
  const RenderConfig c = one_spp();
  EXPECT_DOUBLE_EQ(planned_work_fraction(c, {}, 1, 0.25, 100.0), 0.25);
  EXPECT_DOUBLE_EQ(planned_work_fraction(c, {}, 1, 1.0, 0.0), 1.0);
}

TEST(WorkProgress, TimeLimitedRenderCountsSecondsNotPasses) {
  RenderConfig c = one_spp();
  c.time_limit_s = 10.0;
  // After its first pass a time-limited render is far from done.
  const std::vector<PassRecord> passes = {{1, 0.5, std::nullopt, std::nullopt}};
  EXPECT_NEAR(planned_work_fraction(c, passes, 1, 0.0, 0.5), 0.05, 1e-12);
  EXPECT_NEAR(planned_work_fraction(c, passes, 1, 0.5, 4.0), 0.4, 1e-12);
  EXPECT_DOUBLE_EQ(planned_work_fraction(c, passes, 1, 1.0, 30.0), 1.0);  // never above 1
}

TEST(WorkProgress, TargetErrorPredictsTheSamplesNeeded) {
  RenderConfig c = one_spp();
  c.target_relmse = 0.01;
  // 4 spp gave relMSE 0.04: relMSE ~ 1/N, so 16 spp are needed.
  const std::vector<PassRecord> passes = {{2, 0.1, 0.08, std::nullopt}, {4, 0.2, 0.04, std::nullopt}};
  EXPECT_NEAR(planned_work_fraction(c, passes, 4, 0.0, 0.2), 4.0 / 16.0, 1e-12);
  EXPECT_NEAR(planned_work_fraction(c, passes, 4, 0.5, 0.3), 6.0 / 16.0, 1e-12);
}

TEST(WorkProgress, MaxSppCapCounts) {
  RenderConfig c = one_spp();
  c.time_limit_s = 1000.0;
  c.max_spp = 8;
  const std::vector<PassRecord> passes = {{1, 0.0, std::nullopt, std::nullopt}, {2, 0.0, 0.1, std::nullopt}};
  EXPECT_NEAR(planned_work_fraction(c, passes, 2, 0.5, 0.0), 3.0 / 8.0, 1e-12);
}

}  // namespace
}  // namespace tessera
