// time_to_error on hand-made curves whose crossings are worked out by hand:
// each bracketing pair is chosen so that log target lies halfway (in log
// relMSE) between its points, so the log-log line gives the geometric mean
// of their seconds.
#include "lab/equal_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace tessera {
namespace {

TEST(TimeToError, InterpolatesInLogLogBetweenTheBracketingPoints) {
  // 0.01 is halfway from 0.1 to 0.001 in log: sqrt(1 · 100) = 10 s. Linear
  // interpolation would give 0.1 → 0.001 over 99 s, i.e. 91 s at 0.01.
  const std::vector<ErrorAtTime> curve = {{1.0, 0.1}, {100.0, 0.001}};
  const TimeToError t = time_to_error(curve, 0.01);
  EXPECT_EQ(t.crossing, Crossing::Reached);
  EXPECT_NEAR(t.seconds, 10.0, 1e-12);
  // 0.02 halfway from 0.04 to 0.01: sqrt(2 · 8) = 4 s.
  const std::vector<ErrorAtTime> second = {{1.0, 0.09}, {2.0, 0.04}, {8.0, 0.01}};
  EXPECT_NEAR(time_to_error(second, 0.02).seconds, 4.0, 1e-12);
}

TEST(TimeToError, TakesTheFirstCrossingOfANoisyCurve) {
  // Down through 0.01 between 1 s and 4 s (sqrt(1 · 4) = 2 s), back above it
  // at 8 s, down again at 16 s: the first crossing counts.
  const std::vector<ErrorAtTime> curve = {{1.0, 0.1}, {4.0, 0.001}, {8.0, 0.02}, {16.0, 0.0001}};
  EXPECT_NEAR(time_to_error(curve, 0.01).seconds, 2.0, 1e-12);
}

TEST(TimeToError, APointExactlyOnTheTargetIsItsOwnTime) {
  const std::vector<ErrorAtTime> curve = {{1.0, 0.1}, {2.0, 0.01}, {4.0, 0.001}};
  EXPECT_EQ(time_to_error(curve, 0.01).crossing, Crossing::Reached);
  EXPECT_EQ(time_to_error(curve, 0.01).seconds, 2.0);
  EXPECT_EQ(time_to_error(curve, 0.1).crossing, Crossing::Reached);  // the first point itself
  EXPECT_EQ(time_to_error(curve, 0.1).seconds, 1.0);
  EXPECT_EQ(time_to_error(curve, 0.001).seconds, 4.0);  // the last one
}

TEST(TimeToError, NeverExtrapolates) {
  const std::vector<ErrorAtTime> curve = {{1.0, 0.1}, {2.0, 0.05}};
  const TimeToError below = time_to_error(curve, 0.01);  // the line would reach it at ~10 s
  EXPECT_EQ(below.crossing, Crossing::NotReached);
  EXPECT_FALSE(below.reached());
  const TimeToError above = time_to_error(curve, 0.5);  // already beaten by the first point
  EXPECT_EQ(above.crossing, Crossing::BeforeFirst);
  EXPECT_EQ(above.seconds, 1.0);
  EXPECT_FALSE(above.reached());
  EXPECT_EQ(time_to_error(std::vector<ErrorAtTime>{}, 0.1).crossing, Crossing::NotReached);
}

TEST(TimeToError, SkipsPointsWithoutALogarithm) {
  // (0 s, 0.2) cannot be on a log-log line: the first usable point is already below 0.15.
  const std::vector<ErrorAtTime> curve = {{0.0, 0.2}, {1.0, 0.1}, {4.0, 0.0}, {8.0, 0.01}};
  EXPECT_EQ(time_to_error(curve, 0.15).crossing, Crossing::BeforeFirst);
  // 0.0 relMSE at 4 s is skipped: 0.1 → 0.01 from 1 s to 8 s, halfway at sqrt(8) s.
  EXPECT_NEAR(time_to_error(curve, std::sqrt(0.1 * 0.01)).seconds, std::sqrt(8.0), 1e-12);
}

TEST(TimeToError, NamesItsOutcomesAsTheCsvWritesThem) {
  EXPECT_EQ(crossing_name(Crossing::Reached), "reached");
  EXPECT_EQ(crossing_name(Crossing::BeforeFirst), "before-first-row");
  EXPECT_EQ(crossing_name(Crossing::NotReached), "not-reached");
}

}  // namespace
}  // namespace tessera
