// Next-event estimation towards the environment, measured: towards a uniform
// environment, cosine-weighted sampling about the normal gives a Lambertian
// surface's reflected radiance with zero variance where uniform sphere
// sampling has variance 5/3 (ρL)²; towards a sky with a small sun, the map's
// importance sampling beats uniform sampling of the irradiance by far. The
// strategies are the ones the integrator calls (lights/light_sample.h).
#include "lights/light_sample.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

namespace tessera {
namespace {

struct Moments {
  double sum = 0.0, sum_sq = 0.0;
  int n = 0;
  void add(double x) {
    sum += x;
    sum_sq += x * x;
    ++n;
  }
  [[nodiscard]] double mean() const { return sum / n; }
  [[nodiscard]] double variance() const { return std::max(0.0, (sum_sq - sum * sum / n) / (n - 1)); }
};

constexpr int kSamples = 20000;

/// ρ/π · L · cos⁺ / pdf for directions from `draw`, at normal n.
template <typename Draw>
Moments lambert_estimates(const vec3& n, Draw&& draw) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u01(0.0f, 0.999999f);
  Moments m;
  for (int i = 0; i < kSamples; ++i) {
    float pdf = 0.0f;
    vec3 li(0.0f), wi(0.0f);
    draw(vec2(u01(rng), u01(rng)), wi, li, pdf);
    const float cos = std::max(0.0f, glm::dot(wi, n));
    m.add(pdf > 0.0f ? double(li.y * kInvPi * cos / pdf) : 0.0);
  }
  return m;
}

TEST(EnvironmentNee, CosineSamplingOfAUniformSkyIsExactWhereUniformSamplingIsNoisy) {
  const EnvironmentLight env = EnvironmentLight::uniform(vec3(2.0f));
  const vec3 n = glm::normalize(vec3(0.3f, 0.8f, -0.2f));
  const Moments cosine = lambert_estimates(n, [&](vec2 u, vec3& wi, vec3& li, float& pdf) {
    LightSample s;
    if (!sample_environment_light(env, 1.0f, u, n, s)) return;
    wi = s.wi, li = s.li, pdf = s.pdf;
    EXPECT_NEAR(pdf, environment_nee_pdf(env, wi, n), 1e-5f * pdf);
  });
  const Moments uniform = lambert_estimates(n, [&](vec2 u, vec3& wi, vec3& li, float& pdf) {
    const EnvironmentSample s = env.sample(u);
    wi = s.direction, li = s.radiance, pdf = s.pdf;
  });
  std::printf("Lambertian under a uniform sky (L = 2), per sample: cosine variance %.3g, uniform variance %.4g\n",
              cosine.variance(), uniform.variance());
  EXPECT_NEAR(cosine.mean(), 2.0, 1e-5);
  EXPECT_LT(cosine.variance(), 1e-9);
  // 4 cos⁺ L with cos uniform on [-1, 1]: variance (8/3 − 1) L² = 5/3 · 4; its standard error here is ~0.12.
  EXPECT_NEAR(uniform.mean(), 2.0, 4.0 * std::sqrt(uniform.variance() / kSamples));
  EXPECT_NEAR(uniform.variance(), 5.0 / 3.0 * 4.0, 0.4);
}

/// A 64 × 32 sky: a gradient and a sun of a few texels, 1000× brighter.
RgbImage sun_sky() {
  RgbImage img{64, 32, std::vector<float>(64 * 32 * 3)};
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 64; ++i) {
      const float v = (float(j) + 0.5f) / 32.0f;
      float L = v < 0.5f ? 0.3f + 0.5f * v : 0.05f;
      if (std::abs(i - 10) <= 1 && std::abs(j - 9) <= 1) L = 1000.0f;
      for (int c = 0; c < 3; ++c) img.rgb[(size_t(j) * 64 + size_t(i)) * 3 + size_t(c)] = L;
    }
  return img;
}

TEST(EnvironmentNee, ImportanceSamplingOfASunnySkyBeatsUniformSampling) {
  const EnvironmentLight env = EnvironmentLight::image(sun_sky(), 1.0f, 0.0f);
  const vec3 n(0.0f, 1.0f, 0.0f);
  const Moments importance = lambert_estimates(n, [&](vec2 u, vec3& wi, vec3& li, float& pdf) {
    LightSample s;
    if (!sample_environment_light(env, 1.0f, u, n, s)) return;
    wi = s.wi, li = s.li, pdf = s.pdf;
  });
  const Moments uniform = lambert_estimates(n, [&](vec2 u, vec3& wi, vec3& li, float& pdf) {
    wi = EnvironmentLight::uniform(vec3(1.0f)).sample(u).direction;
    li = env.eval(wi);
    pdf = 0.25f * kInvPi;
  });
  const double se = std::sqrt(importance.variance() / kSamples + uniform.variance() / kSamples);
  std::printf("Lambertian under a sunny sky, per sample: importance variance %.4g, uniform variance %.4g (%.0fx)\n",
              importance.variance(), uniform.variance(), uniform.variance() / importance.variance());
  EXPECT_NEAR(importance.mean(), uniform.mean(), 4.0 * se);
  EXPECT_LT(importance.variance() * 20.0, uniform.variance());
}

}  // namespace
}  // namespace tessera
