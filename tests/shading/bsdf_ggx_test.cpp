// The microfacet BSDFs: GGX normalisation, white-furnace energy (the
// single-scattering loss, a closed form at α = 1, never a gain), reciprocity,
// and chi-square tests of every sampling routine against its own pdf.
#include "shading/bsdf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

namespace tessera {
namespace {

vec3 dir(float theta, float phi) {
  return vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
}

/// Composite Simpson on [a, b] with n (even) intervals.
double simpson(const std::function<double(double)>& f, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += f(a + i * h) * (i % 2 ? 4.0 : 2.0);
  return s * h / 3.0;
}

TEST(GgxDistribution, NdfIsNormalisedOverProjectedArea) {
  for (float alpha : {0.01f, 0.1f, 0.5f, 1.0f}) {
    const ggx::Distribution d{alpha};
    // ∫ D(h) cosθh dω with μ = 1 − t², which spreads the narrow peak at μ = 1.
    const double integral = simpson(
        [&](double t) {
          const double mu = 1.0 - t * t;
          const vec3 h(float(std::sqrt(std::max(0.0, 1.0 - mu * mu))), 0.0f, float(mu));
          return double(d.D(h)) * mu * 2.0 * kPi * 2.0 * t;
        },
        0.0, 1.0, 200000);
    EXPECT_NEAR(integral, 1.0, 2e-3) << "alpha " << alpha;
  }
}

TEST(GgxDistribution, VisibleNormalsIntegrateToOne) {
  for (float alpha : {0.2f, 0.6f, 1.0f}) {
    for (float theta_o : {0.0f, 0.7f, 1.4f}) {
      const ggx::Distribution d{alpha};
      const vec3 wo = dir(theta_o, 0.3f);
      const int nt = 800, np = 400;
      double sum = 0.0;
      for (int i = 0; i < nt; ++i) {
        const double mu = (i + 0.5) / nt;
        for (int j = 0; j < np; ++j) {
          const double phi = 2.0 * kPi * (j + 0.5) / np;
          const vec3 h(float(std::sqrt(1 - mu * mu) * std::cos(phi)), float(std::sqrt(1 - mu * mu) * std::sin(phi)), float(mu));
          sum += d.visible_pdf(wo, h);
        }
      }
      sum *= (1.0 / nt) * (2.0 * kPi / np);
      EXPECT_NEAR(sum, 1.0, 0.01) << "alpha " << alpha << " theta_o " << theta_o;
    }
  }
}

/// Monte Carlo directional albedo ∫ f |cos| dωi by the lobe's own sampling;
/// `transmit_scale` multiplies transmitted samples (undoes radiance's 1/η²).
template <typename Lobe>
double albedo(const Lobe& lobe, const vec3& wo, int n, uint32_t seed, float transmit_scale = 1.0f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    BsdfSample s;
    if (lobe.sample(wo, std::min(u01(rng), kOneMinusEpsilon), vec2(std::min(u01(rng), kOneMinusEpsilon), std::min(u01(rng), kOneMinusEpsilon)), s))
      sum += double(luminance(s.weight)) * (s.transmit ? transmit_scale : 1.0f);
  }
  return sum / n;
}

PrincipledLobes metal(float alpha) { return PrincipledLobes{vec3(0.0f), vec3(1.0f), 0.04f, alpha}; }

TEST(GgxFurnace, SingleScatteringLossAtAlphaOneMatchesClosedForm) {
  // α = 1 makes D uniform (1/π): from normal incidence E = ∫₀^{π/4} 2 tanθ cos2θ dθ = 1 − ln 2.
  const double e = albedo(metal(1.0f), vec3(0.0f, 0.0f, 1.0f), 400000, 1);
  EXPECT_NEAR(e, 1.0 - std::log(2.0), 3e-3);
}

TEST(GgxFurnace, LossGrowsWithRoughnessAndVanishesWhenSmooth) {
  const vec3 wo(0.0f, 0.0f, 1.0f);
  double prev = 1.0 + 1e-3;
  for (float alpha : {0.01f, 0.1f, 0.3f, 0.6f, 1.0f}) {
    const double e = albedo(metal(alpha), wo, 100000, 2);
    EXPECT_LE(e, prev + 2e-3) << "alpha " << alpha;
    prev = e;
    if (alpha <= 0.01f) {
      EXPECT_GT(e, 0.995);
    }
  }
  EXPECT_LT(prev, 0.35);  // α = 1 loses ln 2 of the energy from normal incidence
}

TEST(GgxFurnace, NoLobeEverGainsEnergy) {
  const vec3 white(1.0f);
  for (float alpha : {0.0005f, 0.05f, 0.3f, 0.7f, 1.0f}) {
    for (float mu : {1.0f, 0.6f, 0.25f, 0.05f}) {
      const vec3 wo(std::sqrt(1 - mu * mu), 0.0f, mu);
      const std::string at = "alpha " + std::to_string(alpha) + " cos " + std::to_string(mu);
      EXPECT_LE(albedo(metal(alpha), wo, 40000, 3), 1.003) << "metal " << at;
      // A white dielectric over a white diffuse base: reflects everything it
      // receives (the diffuse weight takes what the specular lobe leaves).
      const PrincipledLobes plastic{white, vec3(0.04f), 0.04f, alpha};
      const double ep = albedo(plastic, wo, 40000, 4);
      EXPECT_LE(ep, 1.01) << "white dielectric " << at;
      EXPECT_GE(ep, 0.97) << "white dielectric " << at;
      for (float eta : {1.5f, 1.0f / 1.5f}) {
        const DielectricLobe glass{alpha, eta, false, white};
        EXPECT_LE(albedo(glass, wo, 40000, 5, eta * eta), 1.003) << "glass eta " << eta << " " << at;
      }
      const DielectricLobe thin{alpha, 1.5f, true, white};
      EXPECT_LE(albedo(thin, wo, 40000, 6), 1.003) << "thin " << at;
      EXPECT_LE(albedo(Bsdf{Bsdf::Kind::Lambert, white}, wo, 20000, 7), 1.0 + 1e-6);
    }
  }
}

TEST(GgxReciprocity, ReflectionIsSymmetric) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  for (int k = 0; k < 2000; ++k) {
    const float alpha = 0.02f + u01(rng);
    const float m = u01(rng);
    const vec3 base(u01(rng), u01(rng), u01(rng));
    const PrincipledLobes p{base * (1 - m), glm::mix(vec3(0.04f), base, m), 0.04f, alpha};
    const vec3 wo = dir(std::acos(std::max(0.02f, u01(rng))), 2 * kPi * u01(rng));
    const vec3 wi = dir(std::acos(std::max(0.02f, u01(rng))), 2 * kPi * u01(rng));
    const vec3 a = p.eval(wo, wi), b = p.eval(wi, wo);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 1e-4f * std::max(1.0f, a[c]));
    const DielectricLobe g{alpha, 1.5f, false, vec3(1.0f)};
    EXPECT_NEAR(g.eval(wo, wi).x, g.eval(wi, wo).x, 1e-4f * std::max(1.0f, g.eval(wo, wi).x));
  }
}

TEST(GgxReciprocity, TransmissionIsSymmetricUpToEtaSquared) {
  // Seen from wi's side the roles swap: the frame flips and η inverts. In
  // radiance units f(wo, wi)/η_o² = f(wi, wo)/η_i² (Veach's generalised
  // reciprocity), i.e. f(wo, wi; η)·η² = f(wi', wo'; 1/η) with η = η_i/η_o;
  // thin-walled transmission is plainly symmetric.
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  const auto flip = [](vec3 v) { return vec3(v.x, v.y, -v.z); };
  int checked = 0;
  for (int k = 0; k < 4000; ++k) {
    const float alpha = 0.05f + u01(rng);
    const float eta = u01(rng) < 0.5f ? 1.5f : 1.0f / 1.33f;
    const vec3 wo = dir(std::acos(std::max(0.02f, u01(rng))), 2 * kPi * u01(rng));
    const vec3 wi = -dir(std::acos(std::max(0.02f, u01(rng))), 2 * kPi * u01(rng));
    const DielectricLobe a{alpha, eta, false, vec3(1.0f)}, b{alpha, 1.0f / eta, false, vec3(1.0f)};
    const float fa = a.eval(wo, wi).x * eta * eta;
    const float fb = b.eval(flip(wi), flip(wo)).x;
    EXPECT_NEAR(fa, fb, 2e-3f * std::max(1.0f, fa));
    checked += fa > 0.0f;
    const DielectricLobe t{alpha, 1.5f, true, vec3(1.0f)};
    EXPECT_NEAR(t.eval(wo, wi).x, t.eval(flip(wi), flip(wo)).x, 1e-3f * std::max(1.0f, t.eval(wo, wi).x));
  }
  EXPECT_GT(checked, 500);
}

/// Regularised upper incomplete gamma Q(a, x) (Numerical Recipes 6.2).
double gamma_q(double a, double x) {
  if (x <= 0.0) return 1.0;
  const double gln = std::lgamma(a);
  if (x < a + 1.0) {
    double ap = a, sum = 1.0 / a, del = sum;
    for (int n = 0; n < 1000; ++n) {
      ap += 1.0;
      del *= x / ap;
      sum += del;
      if (std::abs(del) < std::abs(sum) * 1e-14) break;
    }
    return 1.0 - sum * std::exp(-x + a * std::log(x) - gln);
  }
  double b = x + 1.0 - a, c = 1.0 / 1e-300, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < 1e-300) d = 1e-300;
    c = b + an / c;
    if (std::abs(c) < 1e-300) c = 1e-300;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-14) break;
  }
  return std::exp(-x + a * std::log(x) - gln) * h;
}

/// Pearson's chi-square test of sample() against pdf() on the whole sphere,
/// binned in (cos θ, φ) so every bin has the same solid angle; bins with a
/// small expectation are pooled, and one more bin counts failed samples
/// against the pdf's missing mass. Returns the p-value. The expected counts
/// integrate the pdf on kSub² points per bin: coarser quadrature is itself
/// detectably wrong at 10⁶ samples for rough refraction at grazing angles.
template <typename Lobe>
double chi_square_p(const Lobe& lobe, const vec3& wo, uint32_t seed, int kSub = 24, int kSamples = 200000) {
  constexpr int kTheta = 20, kPhi = 40;
  std::vector<double> expected(kTheta * kPhi, 0.0), observed(kTheta * kPhi, 0.0);
  const double cell = (2.0 / kTheta) * (2.0 * kPi / kPhi) / (kSub * kSub);
  for (int i = 0; i < kTheta; ++i)
    for (int j = 0; j < kPhi; ++j) {
      double e = 0.0;
      for (int a = 0; a < kSub; ++a)
        for (int b = 0; b < kSub; ++b) {
          const double z = -1.0 + 2.0 * (i + (a + 0.5) / kSub) / kTheta;
          const double phi = 2.0 * kPi * (j + (b + 0.5) / kSub) / kPhi;
          const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
          e += lobe.pdf(wo, vec3(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z)));
        }
      expected[size_t(i * kPhi + j)] = e * cell * kSamples;
    }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  double failures = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    BsdfSample s;
    const float ul = std::min(u01(rng), kOneMinusEpsilon);
    const vec2 u(std::min(u01(rng), kOneMinusEpsilon), std::min(u01(rng), kOneMinusEpsilon));
    if (!lobe.sample(wo, ul, u, s)) {
      failures += 1.0;
      continue;
    }
    EXPECT_FALSE(s.delta);
    // The sample's own pdf and weight agree with pdf() and eval().
    const float p = lobe.pdf(wo, s.wi);
    EXPECT_NEAR(s.pdf, p, 1e-3f * std::max(1.0f, p));
    const vec3 w = lobe.eval(wo, s.wi) * (std::abs(s.wi.z) / p);
    EXPECT_NEAR(s.weight.x, w.x, 1e-3f * std::max(1.0f, w.x));
    const int i = std::clamp(int((s.wi.z + 1.0f) * 0.5f * kTheta), 0, kTheta - 1);
    float phi = std::atan2(s.wi.y, s.wi.x);
    if (phi < 0.0f) phi += 2.0f * kPi;
    const int j = std::clamp(int(phi / (2.0f * kPi) * kPhi), 0, kPhi - 1);
    observed[size_t(i * kPhi + j)] += 1.0;
  }
  double total_expected = 0.0;
  for (double e : expected) total_expected += e;
  expected.push_back(std::max(0.0, kSamples - total_expected));
  observed.push_back(failures);
  // Pool the smallest expectations until each pooled bin expects >= 5.
  std::vector<size_t> order(expected.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return expected[a] < expected[b]; });
  double chi2 = 0.0, pool_e = 0.0, pool_o = 0.0;
  int dof = -1;
  for (size_t k : order) {
    pool_e += expected[k];
    pool_o += observed[k];
    if (pool_e < 5.0) continue;
    chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
    ++dof;
    pool_e = pool_o = 0.0;
  }
  if (pool_o > 0.0 && pool_e == 0.0) return 0.0;  // samples where the pdf says none can be
  EXPECT_GT(dof, 5);
  return gamma_q(0.5 * dof, 0.5 * chi2);
}

constexpr double kSignificance = 0.001;

TEST(GgxSampling, PrincipledMatchesItsPdf) {
  int seed = 100;
  for (float alpha : {0.25f, 0.6f, 1.0f})
    for (float m : {0.0f, 0.5f, 1.0f})
      for (float theta : {0.5f, 1.3f}) {
        const vec3 base(0.8f, 0.5f, 0.2f);
        const PrincipledLobes p{base * (1 - m), glm::mix(vec3(0.04f), base, m), 0.04f, alpha};
        EXPECT_GT(chi_square_p(p, dir(theta, 0.4f), uint32_t(seed++)), kSignificance)
            << "alpha " << alpha << " metallic " << m << " theta " << theta;
      }
}

TEST(GgxSampling, RoughDielectricMatchesItsPdf) {
  int seed = 200;
  for (float alpha : {0.3f, 0.7f})
    for (float eta : {1.5f, 1.0f / 1.5f})
      for (float theta : {0.4f, 1.2f})
        for (bool thin : {false, true}) {
          const DielectricLobe g{alpha, eta, thin, vec3(0.9f)};
          EXPECT_GT(chi_square_p(g, dir(theta, 1.0f), uint32_t(seed++)), kSignificance)
              << "alpha " << alpha << " eta " << eta << " theta " << theta << " thin " << thin;
        }
}

TEST(GgxSampling, TransmissiveMixtureMatchesItsPdf) {
  Bsdf b;
  b.kind = Bsdf::Kind::Principled;
  b.pr = PrincipledLobes{vec3(0.3f), vec3(0.04f), 0.04f, 0.4f};
  b.mix_t = 0.6f;
  b.di = DielectricLobe{0.4f, 1.5f, false, vec3(1.0f)};
  EXPECT_GT(chi_square_p(b, dir(0.8f, 0.0f), 300), kSignificance);
  EXPECT_GT(chi_square_p(Bsdf{Bsdf::Kind::Lambert, vec3(0.5f)}, dir(0.8f, 0.0f), 301), kSignificance);
}

TEST(GgxSampling, ChiSquareRejectsAWrongPdf) {
  // The test must be able to fail: a lobe whose pdf claims a different roughness.
  struct Mismatched {
    PrincipledLobes sampler, claimed;
    [[nodiscard]] bool sample(const vec3& wo, float ul, vec2 u, BsdfSample& s) const {
      if (!sampler.sample(wo, ul, u, s)) return false;
      s.pdf = claimed.pdf(wo, s.wi);
      s.weight = claimed.eval(wo, s.wi) * (s.wi.z / s.pdf);
      return true;
    }
    [[nodiscard]] float pdf(const vec3& wo, const vec3& wi) const { return claimed.pdf(wo, wi); }
    [[nodiscard]] vec3 eval(const vec3& wo, const vec3& wi) const { return claimed.eval(wo, wi); }
  };
  const Mismatched m{PrincipledLobes{vec3(0.0f), vec3(1.0f), 0.04f, 0.3f}, PrincipledLobes{vec3(0.0f), vec3(1.0f), 0.04f, 0.36f}};
  EXPECT_LT(chi_square_p(m, dir(0.5f, 0.0f), 400), 1e-6);
}

TEST(GgxSampling, SmoothLobesAreDeltas) {
  const vec3 wo = dir(0.6f, 0.2f);
  BsdfSample s;
  const PrincipledLobes mirror{vec3(0.0f), vec3(1.0f), 0.04f, 0.0f};
  ASSERT_TRUE(mirror.sample(wo, 0.5f, vec2(0.3f), s));
  EXPECT_TRUE(s.delta);
  EXPECT_NEAR(s.wi.x, -wo.x, 1e-6f);
  EXPECT_NEAR(s.wi.z, wo.z, 1e-6f);
  EXPECT_EQ(mirror.pdf(wo, s.wi), 0.0f);  // light sampling cannot reach a delta
  const DielectricLobe glass{0.0f, 1.5f, false, vec3(1.0f)};
  ASSERT_TRUE(glass.sample(wo, 0.99f, vec2(0.3f), s));
  EXPECT_TRUE(s.delta && s.transmit);
  // Snell: sin θt = sin θi / η.
  EXPECT_NEAR(std::sqrt(s.wi.x * s.wi.x + s.wi.y * s.wi.y), std::sin(0.6f) / 1.5f, 1e-5f);
}

}  // namespace
}  // namespace tessera

namespace tessera {
namespace {

Bsdf layered(float coat, float coat_alpha, vec3 sheen_color, float sheen_roughness) {
  Bsdf b;
  b.kind = Bsdf::Kind::Layered;
  b.pr = PrincipledLobes{vec3(0.5f, 0.4f, 0.3f), vec3(0.04f), 0.04f, 0.3f};
  b.layers = LayerLobes{coat, coat_alpha, sheen_color, sheen_roughness};
  return b;
}

TEST(LayeredSampling, ClearcoatAndSheenMixtureMatchesItsPdf) {
  EXPECT_GT(chi_square_p(layered(0.8f, 0.1f, vec3(0.6f, 0.5f, 0.4f), 0.5f), dir(0.8f, 0.0f), 500), kSignificance);
  EXPECT_GT(chi_square_p(layered(1.0f, 0.3f, vec3(0.0f), 0.0f), dir(1.2f, 0.3f), 501), kSignificance);
  EXPECT_GT(chi_square_p(layered(0.0f, 0.0f, vec3(1.0f), 0.2f), dir(0.3f, 0.3f), 502), kSignificance);
}

// The sheen albedo table against a direct Monte Carlo estimate of
// ∫ f cos dω (uniform hemisphere samples): within 1% where the lobe returns
// a fair share of the light, and within 0.001 of the incoming light where it
// returns almost none (a smooth sheen seen head-on: the table interpolates a
// lobe that changes as sin^(1/α) between its roughness rows).
TEST(LayeredSampling, SheenAlbedoTableMatchesItsLobe) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  for (const float roughness : {0.2f, 0.5f, 1.0f})
    for (const float mu : {0.2f, 0.6f, 0.95f}) {
      const vec3 wo(std::sqrt(1.0f - mu * mu), 0.0f, mu);
      const float alpha = sheen::alpha_from_roughness(roughness);
      double sum = 0.0, sum2 = 0.0;
      constexpr int n = 400000;
      for (int i = 0; i < n; ++i) {
        const vec3 wi = sheen::sample(vec2(u01(rng), u01(rng)));
        const double x = double(sheen::eval(alpha, wo, wi) * wi.z / sheen::pdf(wi));
        sum += x;
        sum2 += x * x;
      }
      const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
      EXPECT_LT(se, std::max(0.003 * mean, 1e-4));
      EXPECT_NEAR(SheenAlbedo::get().E(mu, roughness), mean, std::max(0.01 * mean, 1e-3))
          << "roughness " << roughness << ", mu " << mu;
    }
}

// A mirror coat over a base: a delta with the coat's share c·Fc(μo), and
// the base below it dimmed by exactly that share.
TEST(LayeredSampling, AMirrorCoatIsADeltaWithItsFresnelShare) {
  const Bsdf b = layered(1.0f, 0.0f, vec3(0.0f), 0.0f);
  const vec3 wo = dir(1.0f, 0.0f);
  const float fc = ggx::schlick(LayerLobes::kCoatF0, wo.z);
  BsdfSample s;
  ASSERT_TRUE(b.sample(wo, 0.5f * fc, vec2(0.3f), s));
  EXPECT_TRUE(s.delta);
  EXPECT_NEAR(s.pdf, fc, 1e-6f);
  EXPECT_NEAR(s.wi.z, wo.z, 1e-6f);
  const vec3 wi = dir(0.5f, 2.0f);
  Bsdf base = b;
  base.kind = Bsdf::Kind::Principled;
  EXPECT_NEAR(b.eval(wo, wi).x, (1.0f - fc) * base.eval(wo, wi).x, 1e-6f);
}

}  // namespace
}  // namespace tessera
