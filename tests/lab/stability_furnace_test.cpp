// The furnace's geometric series at stiff albedos and deep paths, at fixed
// depths without Russian roulette: within 0.5% of the closed form, and
// within 4 standard errors of it (a bias hidden by the tolerance would show).
#include "support/furnace_cases.h"
#include "support/stability_report.h"

namespace tessera::stability {
namespace {

using test::FurnaceCase;

class StabilityFixedDepthFurnace : public ::testing::TestWithParam<FurnaceCase> {};

TEST_P(StabilityFixedDepthFurnace, MatchesTheClosedForm) {
  const FurnaceResult r = furnace_fixed_depth(GetParam().albedo, GetParam().depth);
  report(r.row());
  EXPECT_LE(r.rel_err, 0.005);
  EXPECT_LE(r.rel_err, 4.0 * r.rel_se + 1e-6);
  EXPECT_EQ(r.nonfinite, 0u);
}

INSTANTIATE_TEST_SUITE_P(AlbedoAndDepth, StabilityFixedDepthFurnace,
                         ::testing::ValuesIn(test::furnace_cases({0.5f, 0.9f, 0.99f, 0.999f}, {0, 1, 10, 100, 1000})),
                         test::furnace_case_name<3>);

TEST(StabilityFurnace, ClosedForm) {
  EXPECT_DOUBLE_EQ(furnace_expected(0.5, 0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(furnace_expected(0.5, 2, 1.0), 1.75);
  EXPECT_NEAR(furnace_expected(0.999, 1000, 1.0), (1.0 - std::pow(0.999, 1001)) / 0.001, 1e-9);
}

}  // namespace
}  // namespace tessera::stability
