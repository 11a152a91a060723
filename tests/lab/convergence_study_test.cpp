// The rules of `tessera converge` that need no renderer: which pass fits the
// time left, how the time is split between samplers, and the
// time-to-equal-error table, on made-up timings and rows.
#include "lab/convergence_study.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace tessera {
namespace {

using namespace std::chrono_literals;

TEST(ConvergenceBudget, PredictsAPassFromTheLastOneInProportionToItsSamples) {
  // 4 spp took 0.4 s of tiles and 0.01 s of metrics: 8 spp, 0.8 + 0.01 s.
  const PassCost last{4, 0.4, 0.01};
  EXPECT_DOUBLE_EQ(predicted_pass_seconds(last, 8), 0.81);
  EXPECT_DOUBLE_EQ(predicted_pass_seconds(last, 1), 0.11);
  EXPECT_TRUE(next_pass_fits(last, 8, 0.81));
  EXPECT_FALSE(next_pass_fits(last, 8, 0.80));
  EXPECT_FALSE(next_pass_fits(last, 8, -1.0));  // the share is already over
}

TEST(ConvergenceBudget, TheFixedPartCountsEvenWhenRenderingIsFree) {
  // A pass whose tiles cost nothing still has its metrics to pay.
  const PassCost last{2, 0.0, 0.3};
  EXPECT_TRUE(next_pass_fits(last, 1024, 0.3));
  EXPECT_FALSE(next_pass_fits(last, 1024, 0.29));
}

TEST(ConvergenceBudget, PredictsTheNextAdaptiveRenderFromTheLastTwo) {
  const double none[] = {0.0};
  EXPECT_DOUBLE_EQ(predicted_next_render_seconds(std::span<const double>(none, 0)), 0.0);
  const double one[] = {1.5};
  EXPECT_DOUBLE_EQ(predicted_next_render_seconds(one), 3.0);  // twice: the relMSE about halves
  const double three[] = {1.0, 2.0, 3.0};
  EXPECT_DOUBLE_EQ(predicted_next_render_seconds(three), 4.5);  // 3 · 3/2
  const double noisy[] = {2.0, 1.0};
  EXPECT_DOUBLE_EQ(predicted_next_render_seconds(noisy), 1.0);  // never less than the last
}

TEST(ConvergenceBudget, EachSamplerGetsAnEqualShareOfWhatIsLeft) {
  const StudyClock::time_point now{100s};
  EXPECT_EQ(share_end(now, now + 12s, 4), now + 3s);
  EXPECT_EQ(share_end(now, now + 12s, 1), now + 12s);  // the last sampler gets all that is left
  EXPECT_EQ(share_end(now, now - 1s, 3), now);          // nothing left: no share
  EXPECT_EQ(share_end(now, now + 12s, 0), now);
}

ConvergenceRow row(SamplerType s, double seconds, double relmse) {
  ConvergenceRow r;
  r.method = {false, s};
  r.seconds = seconds;
  r.relmse = relmse;
  return r;
}

TEST(EqualErrorTable, ComparesEachSamplerWithTheFirst) {
  // independent reaches 0.01 at sqrt(1 · 100) = 10 s; sobol-owen at
  // sqrt(1 · 16) = 4 s: 2.5× faster. Neither reaches 1e-4; sobol-owen alone
  // reaches 1e-3, exactly on a row, so it has a time but no ratio.
  const std::vector<ConvergenceRow> rows = {
      row(SamplerType::Independent, 1.0, 0.1),  row(SamplerType::Independent, 100.0, 0.001 * 1.0000001),
      row(SamplerType::SobolOwen, 1.0, 0.1),    row(SamplerType::SobolOwen, 16.0, 0.001),
  };
  const double targets[] = {0.01, 0.001};
  const std::vector<EqualErrorRow> t = equal_error_table(rows, targets);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(method_name(t[0].method), "independent");
  EXPECT_NEAR(t[0].time.seconds, 10.0, 1e-4);
  EXPECT_NEAR(*t[0].speedup, 1.0, 1e-12);
  EXPECT_EQ(t[1].time.crossing, Crossing::NotReached);
  EXPECT_FALSE(t[1].speedup);
  EXPECT_EQ(method_name(t[2].method), "sobol-owen");
  EXPECT_NEAR(t[2].time.seconds, 4.0, 1e-12);
  EXPECT_NEAR(*t[2].speedup, 10.0 / 4.0, 1e-4);
  EXPECT_EQ(t[3].time.crossing, Crossing::Reached);
  EXPECT_EQ(t[3].time.seconds, 16.0);
  EXPECT_FALSE(t[3].speedup) << "the baseline never got there";
}

TEST(ConvergenceDefaults, EverySamplerOncePlainMonteCarloFirst) {
  EXPECT_EQ(kDefaultConvergeSamplers[0], SamplerType::Independent);
  EXPECT_EQ(std::count(kDefaultConvergeSamplers.begin(), kDefaultConvergeSamplers.end(), SamplerType::SobolOwen), 1);
  EXPECT_EQ(std::size(kDefaultConvergeSamplers), std::size(kAllSamplerTypes));
  for (const SamplerType s : kAllSamplerTypes)
    EXPECT_EQ(std::count(kDefaultConvergeSamplers.begin(), kDefaultConvergeSamplers.end(), s), 1)
        << sampler_type_name(s);
}

TEST(ConvergenceDefaults, TheMethodsAreTheSamplersThenAdaptive) {
  const std::vector<ConvergenceMethod> m = default_convergence_methods();
  ASSERT_EQ(m.size(), kDefaultConvergeSamplers.size() + 1);
  for (size_t i = 0; i < kDefaultConvergeSamplers.size(); ++i)
    EXPECT_EQ(m[i], (ConvergenceMethod{false, kDefaultConvergeSamplers[i]}));
  EXPECT_TRUE(m.back().adaptive);
  EXPECT_EQ(method_list(m), sampler_list(kDefaultConvergeSamplers) + ",adaptive");
  for (const ConvergenceMethod& x : m) EXPECT_EQ(method_name(*parse_method(method_name(x))), method_name(x));
  EXPECT_FALSE(parse_method("adaptiv"));
}

TEST(ConvergenceDefaults, ListsSamplersAsSamplersTakesThem) {
  const SamplerType two[] = {SamplerType::SobolOwen, SamplerType::Independent};
  EXPECT_EQ(sampler_list(two), "sobol-owen,independent");
  EXPECT_EQ(sampler_list({}), "");
}

}  // namespace
}  // namespace tessera
