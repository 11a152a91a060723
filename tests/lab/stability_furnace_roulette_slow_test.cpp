// Russian roulette at max_depth 1000 for stiff albedos: the estimator stays
// unbiased and its variance finite (survival = throughput), so the mean is
// within 0.5% of the closed form. Slow (tens of seconds): label "slow".
#include "support/stability_report.h"

namespace tessera::stability {
namespace {

class StabilityRouletteFurnace : public ::testing::TestWithParam<float> {};

TEST_P(StabilityRouletteFurnace, MatchesTheClosedFormAtDepth1000) {
  const FurnaceResult r = furnace_roulette(GetParam(), 1000);
  report(r.row());
  EXPECT_LE(r.rel_err, 0.005);
  EXPECT_LE(r.rel_err, 4.0 * r.rel_se + 1e-6);
  EXPECT_LT(r.rel_se, 0.002) << "enough samples to resolve 0.5%";
  EXPECT_EQ(r.nonfinite, 0u);
}

INSTANTIATE_TEST_SUITE_P(Albedo, StabilityRouletteFurnace, ::testing::Values(0.5f, 0.9f, 0.99f, 0.999f),
                         [](const auto& info) { return "albedo_index_" + std::to_string(info.index); });

}  // namespace
}  // namespace tessera::stability
