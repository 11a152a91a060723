// Does a render's own error estimate (est_relmse, from the per-pixel sample
// variance) predict its true error against a high-spp reference?
//  - independent samples: the sample variance is unbiased, so the estimate
//    must match the true relMSE within a factor 1.5 on average over seeds;
//  - low-discrepancy samplers (Halton, Sobol): samples are not independent, the sample
//    variance ignores their negative correlation, and the estimate overstates
//    the true error (measured here and in README; asserted to be >= 1).
#include "render/error_metrics.h"
#include "io/gltf_loader.h"
#include "scheduler/render_session.h"
#include "support/cornell_bunny.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace tessera {
namespace {

constexpr int kSeeds = 4;
constexpr uint64_t kSpp = 16;
constexpr uint64_t kRefSpp = 512;

RenderConfig config(SamplerType s, uint64_t seed) {
  RenderConfig c;
  c.width = 32;
  c.height = 32;
  c.max_depth = 3;
  c.threads = 2;
  c.tile_size = 16;
  c.spp = {1, 1};  // no strata: the sampler alone decides
  c.sampler = s;
  c.seed = seed;
  return c;
}

struct Reference {
  RgbImage image;
  double own_relmse = 0.0;  ///< the reference's own noise in relMSE terms
};

const Reference& reference() {
  static const Reference r = [] {
    ArenaPool pool;
    RenderSession ref(pool, test::cornell_bunny(), config(SamplerType::Independent, 1000));
    (void)ref.add_samples(kRefSpp);
    Reference out;
    out.image = ref.film().image();
    // E[(I − R)²] = Var(I) + Var(R): take the reference's (unbiased, iid) share out.
    for (const FilmPixel& p : ref.film().pixels())
      for (int c = 0; c < 3; ++c) out.own_relmse += p.variance_of_mean(c) / (p.mean(c) * p.mean(c) + kRelMseEpsilon);
    out.own_relmse /= double(3 * ref.film().pixels().size());
    return out;
  }();
  return r;
}

/// Mean over seeds of estimated and of true relMSE at kSpp samples per pixel.
std::pair<double, double> estimate_and_truth(SamplerType s) {
  ArenaPool pool;
  double est = 0.0, truth = 0.0;
  for (int k = 0; k < kSeeds; ++k) {
    RenderSession session(pool, test::cornell_bunny(), config(s, uint64_t(k)));
    (void)session.add_samples(kSpp);
    est += estimated_relmse(session.film()).value();
    truth += reference_error(session.film(), reference().image).relmse - reference().own_relmse;
  }
  return {est / kSeeds, truth / kSeeds};
}

TEST(VarianceEstimator, IndependentEstimateMatchesTrueRelMseWithinFactor1_5) {
  const auto [est, truth] = estimate_and_truth(SamplerType::Independent);
  std::printf("independent: est %.5g true %.5g ratio %.3f (reference noise %.3g)\n", est, truth, est / truth,
              reference().own_relmse);
  ASSERT_GT(truth, 0.0);
  EXPECT_LT(est / truth, 1.5);
  EXPECT_GT(est / truth, 1.0 / 1.5);
}

class QmcEstimate : public ::testing::TestWithParam<SamplerType> {};

TEST_P(QmcEstimate, OverstatesTheTrueError) {
  const auto [est, truth] = estimate_and_truth(GetParam());
  std::printf("%s: est %.5g true %.5g ratio %.3f\n", std::string(sampler_type_name(GetParam())).c_str(), est, truth,
              est / truth);
  RecordProperty("ratio", std::to_string(est / truth));
  ASSERT_GT(truth, 0.0);
  EXPECT_GE(est / truth, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Samplers, QmcEstimate,
                         ::testing::Values(SamplerType::HaltonOwen, SamplerType::HaltonPermute,
                                           SamplerType::HaltonNone, SamplerType::SobolOwen),
                         [](const auto& info) {
                           std::string n(sampler_type_name(info.param));
                           for (char& ch : n) ch = ch == '-' ? '_' : ch;
                           return n;
                         });

}  // namespace
}  // namespace tessera
