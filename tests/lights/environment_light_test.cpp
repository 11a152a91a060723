// The environment light against its stated conventions (direction ↔ (u, v),
// texel centres, bilinear wrap/clamp, rotation by the matrix R_y), and its
// sampling against its pdf: the pdf integrates to 1, sample() draws from it
// (chi-square), and eval/pdf estimates the map's integral. Each statistical
// check is also run on a pdf that drops the sin θ Jacobian, which it must
// reject, so the checks are known to have the power to fail.
#include "lights/environment_light.h"
#include "core/input_error.h"
#include "core/pcg32.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <numeric>

namespace tessera {
namespace {

constexpr double kPiD = 3.14159265358979323846;

template <typename Fn>
RgbImage make_map(int w, int h, Fn&& fn) {
  RgbImage img{w, h, std::vector<float>(size_t(w) * size_t(h) * 3)};
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const vec3 c = fn(i, j);
      float* p = &img.rgb[(size_t(j) * size_t(w) + size_t(i)) * 3];
      p[0] = c.x, p[1] = c.y, p[2] = c.z;
    }
  return img;
}

/// R_y(a) as the convention writes it, row by row (glm::mat3 is column-major).
mat3 rotation_y(float deg) {
  const float a = glm::radians(deg), c = std::cos(a), s = std::sin(a);
  return glm::transpose(mat3(c, 0, s,  //
                             0, 1, 0,  //
                             -s, 0, c));
}

/// The texel-centre direction of cell (i, j) of a w × h map, unrotated.
vec3 centre(int i, int j, int w, int h) { return equirect_direction(vec2((i + 0.5f) / w, (j + 0.5f) / h)); }

void expect_vec_near(vec3 a, vec3 b, float tol, const std::string& what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

/// ∫ f(d) dω by the midpoint rule in (θ, φ).
template <typename Fn>
dvec3 sphere_quadrature(Fn&& f, int n_theta, int n_phi) {
  dvec3 sum(0.0);
  const double dt = kPiD / n_theta, dp = 2.0 * kPiD / n_phi;
  for (int t = 0; t < n_theta; ++t) {
    const double theta = (t + 0.5) * dt, st = std::sin(theta);
    for (int p = 0; p < n_phi; ++p) {
      const double phi = (p + 0.5) * dp;
      const vec3 d(float(st * std::sin(phi)), float(std::cos(theta)), float(-st * std::cos(phi)));
      sum += dvec3(f(d)) * (st * dt * dp);
    }
  }
  return sum;
}

/// A map with smooth variation, a black block (zero radiance must get zero
/// samples there, nonzero around it), and a small bright "sun".
RgbImage test_map() {
  Pcg32 rng(7, 11);
  RgbImage m = make_map(16, 8, [&](int i, int j) {
    const float base = 0.2f + 0.8f * rng.next_float();
    return vec3(base, 0.5f * base + 0.3f * float(j) / 8.0f, 0.1f + 0.05f * float(i));
  });
  for (int j = 5; j < 7; ++j)
    for (int i = 9; i < 13; ++i)
      for (int c = 0; c < 3; ++c) m.rgb[(size_t(j) * 16 + size_t(i)) * 3 + size_t(c)] = 0.0f;
  for (int c = 0; c < 3; ++c) m.rgb[(size_t(2) * 16 + 4) * 3 + size_t(c)] = 60.0f;
  return m;
}

// ---------------------------------------------------------------------------
// Direction mapping and lookups.

TEST(EnvironmentMapping, AxesLandWhereTheConventionSays) {
  const auto uv = [](vec3 d) { return equirect_uv(d); };
  EXPECT_NEAR(uv({0, 0, -1}).y, 0.5f, 1e-6f);
  EXPECT_NEAR(std::min(uv({0, 0, -1}).x, 1.0f - uv({0, 0, -1}).x), 0.0f, 1e-6f);  // the seam
  EXPECT_NEAR(uv({1, 0, 0}).x, 0.25f, 1e-6f);
  EXPECT_NEAR(uv({0, 0, 1}).x, 0.5f, 1e-6f);
  EXPECT_NEAR(uv({-1, 0, 0}).x, 0.75f, 1e-6f);
  EXPECT_NEAR(uv({1, 0, -1}).x, 0.125f, 1e-6f);  // between −Z and +X: u grows from −Z towards +X
  EXPECT_NEAR(uv({0, 1, 0}).y, 0.0f, 1e-6f);      // +Y: top row
  EXPECT_NEAR(uv({0, -1, 0}).y, 1.0f, 1e-6f);
  EXPECT_NEAR(uv({1, 1, 0}).y, 0.25f, 1e-6f);
  EXPECT_NEAR(uv({3, 0, 0}).x, 0.25f, 1e-6f);  // length does not matter
  EXPECT_NEAR(uv({0, 0, 5}).y, 0.5f, 1e-6f);
}

TEST(EnvironmentMapping, DirectionIsTheInverseOfUv) {
  Pcg32 rng(1, 2);
  for (int k = 0; k < 1000; ++k) {
    const vec2 uv(rng.next_float(), 0.01f + 0.98f * rng.next_float());
    const vec3 d = equirect_direction(uv);
    EXPECT_NEAR(glm::length(d), 1.0f, 1e-5f);
    const vec2 back = equirect_uv(d);
    EXPECT_NEAR(std::remainder(back.x - uv.x, 1.0f), 0.0f, 1e-5f);
    EXPECT_NEAR(back.y, uv.y, 1e-5f);
  }
}

TEST(EnvironmentLookup, TexelCentresHoldTheTexelAndBetweenIsBilinear) {
  const vec3 hot(5.0f, 10.0f, 15.0f);
  const auto map = make_map(8, 4, [&](int i, int j) { return i == 2 && j == 1 ? hot : vec3(0.0f); });
  const EnvironmentLight l = EnvironmentLight::image(map, 1.0f, 0.0f);
  expect_vec_near(l.eval(centre(2, 1, 8, 4)), hot, 1e-4f, "at the centre");
  for (const auto& [i, j] : {std::pair{1, 1}, {3, 1}, {2, 0}, {2, 2}, {3, 2}})
    expect_vec_near(l.eval(centre(i, j, 8, 4)), vec3(0.0f), 1e-4f, "at a neighbour's centre");
  // Half-way to the next centre in u, in v, and in both.
  expect_vec_near(l.eval(equirect_direction({3.0f / 8, 1.5f / 4})), 0.5f * hot, 1e-4f, "half-way in u");
  expect_vec_near(l.eval(equirect_direction({2.5f / 8, 2.0f / 4})), 0.5f * hot, 1e-4f, "half-way in v");
  expect_vec_near(l.eval(equirect_direction({3.0f / 8, 2.0f / 4})), 0.25f * hot, 1e-4f, "half-way in both");
  expect_vec_near(l.eval(equirect_direction({2.75f / 8, 1.5f / 4})), 0.75f * hot, 1e-4f, "a quarter of the way");
  // Scale: strength multiplies.
  const EnvironmentLight s = EnvironmentLight::image(map, 3.0f, 0.0f);
  expect_vec_near(s.eval(centre(2, 1, 8, 4)), 3.0f * hot, 1e-3f, "strength");
}

TEST(EnvironmentLookup, WrapsInUAndClampsInV) {
  // Column i holds i + 1: axes on the horizon (v = ½, between rows 1 and 2 of
  // a column-constant map) fall half-way between two column centres.
  const auto cols = EnvironmentLight::image(make_map(8, 4, [](int i, int) { return vec3(float(i + 1)); }), 1, 0);
  EXPECT_NEAR(cols.eval({0, 0, -1}).x, 0.5f * (8 + 1), 1e-4f);  // the seam: last and first column
  EXPECT_NEAR(cols.eval({1, 0, 0}).x, 0.5f * (2 + 3), 1e-4f);   // u = ¼: x = 8u − ½ = 1.5, between columns 1 and 2
  EXPECT_NEAR(cols.eval({0, 0, 1}).x, 0.5f * (4 + 5), 1e-4f);
  EXPECT_NEAR(cols.eval({-1, 0, 0}).x, 0.5f * (6 + 7), 1e-4f);
  EXPECT_NEAR(cols.eval(equirect_direction({0.25f / 8, 0.5f})).x, 0.75f * 1 + 0.25f * 8, 1e-4f);  // wrapping
  // Row j holds j + 1: +Y and −Y are clamped to the first and last row.
  const auto rows = EnvironmentLight::image(make_map(8, 4, [](int, int j) { return vec3(float(j + 1)); }), 1, 0);
  EXPECT_NEAR(rows.eval({0, 1, 0}).x, 1.0f, 1e-5f);
  EXPECT_NEAR(rows.eval({0.01f, 1, 0.02f}).x, 1.0f, 1e-5f);
  EXPECT_NEAR(rows.eval({0, -1, 0}).x, 4.0f, 1e-5f);
  EXPECT_NEAR(rows.eval({1, 0, 0}).x, 2.5f, 1e-4f);  // horizon: between rows 1 and 2
  EXPECT_NEAR(rows.eval(equirect_direction({0.3f, 1.0f / 8})).x, 1.0f, 1e-4f);  // row 0's centre
}

// ---------------------------------------------------------------------------
// Rotation.

TEST(EnvironmentRotation, NinetyDegreesTakesPlusXToMinusZ) {
  // 6 × 3: column 1's centre is u = ¼ and row 1's is v = ½, so texel (1, 1) is drawn at +X.
  const vec3 hot(100.0f);
  const auto map = make_map(6, 3, [&](int i, int j) { return i == 1 && j == 1 ? hot : vec3(0.0f); });
  const EnvironmentLight plain = EnvironmentLight::image(map, 1, 0);
  expect_vec_near(plain.eval({1, 0, 0}), hot, 1e-3f, "unrotated, at +X");

  const EnvironmentLight turned = EnvironmentLight::image(map, 1, 90);
  const vec3 seen = rotation_y(90) * vec3(1, 0, 0);
  expect_vec_near(seen, vec3(0, 0, -1), 1e-6f, "the matrix itself");
  expect_vec_near(turned.eval(seen), hot, 1e-3f, "rotated, at R·(+X)");
  expect_vec_near(turned.eval({1, 0, 0}), vec3(0.0f), 1e-3f, "rotated, no longer at +X");
  // The brightest direction over a fine scan is −Z.
  float best = -1;
  vec3 arg(0.0f);
  for (int t = 1; t < 180; ++t)
    for (int p = 0; p < 360; ++p) {
      const vec3 d = equirect_direction({(p + 0.5f) / 360, t / 180.0f});
      const float y = turned.eval(d).x;
      if (y > best) best = y, arg = d;
    }
  EXPECT_GT(glm::dot(arg, vec3(0, 0, -1)), 0.999f) << arg.x << " " << arg.y << " " << arg.z;
}

TEST(EnvironmentRotation, AnyAngleMovesEveryFeatureByTheMatrix) {
  const RgbImage map = test_map();
  const EnvironmentLight plain = EnvironmentLight::image(map, 1, 0);
  Pcg32 rng(3, 4);
  for (float deg : {-30.0f, 37.0f, 90.0f, 180.0f, 200.0f, 725.0f}) {
    const EnvironmentLight turned = EnvironmentLight::image(map, 1, deg);
    const mat3 r = rotation_y(deg);
    for (int k = 0; k < 2000; ++k) {
      const vec3 l = equirect_direction({rng.next_float(), 0.02f + 0.96f * rng.next_float()});
      const vec3 d = r * l;
      const vec3 a = turned.eval(d), b = plain.eval(l);
      expect_vec_near(a, b, 2e-3f * (1.0f + max_component(b)), "eval at " + std::to_string(deg));
      EXPECT_NEAR(turned.pdf(d), plain.pdf(l), 1e-3f * plain.pdf(l) + 1e-6f) << deg;
    }
    // Samples too: un-rotating a sample gives a direction the plain map gives the same radiance and pdf.
    for (int k = 0; k < 2000; ++k) {
      const EnvironmentSample s = turned.sample({rng.next_float(), rng.next_float()});
      if (s.pdf == 0.0f) continue;
      const vec3 l = glm::transpose(r) * s.direction;
      expect_vec_near(plain.eval(l), s.radiance, 2e-3f * (1.0f + max_component(s.radiance)), "sample");
      EXPECT_NEAR(plain.pdf(l), s.pdf, 2e-3f * s.pdf) << deg;
    }
  }
}

// ---------------------------------------------------------------------------
// Sampling.

using PdfFn = std::function<float(const vec3&)>;

/// The pdf with the sin θ Jacobian dropped (renormalised in the checks that
/// need it): what the statistical checks must catch.
PdfFn without_sin_theta(const EnvironmentLight& l) {
  return [&l](const vec3& d) { return l.distribution().pdf(l.map_uv(d)) / (2.0f * kPi * kPi); };
}

double pdf_integral(const PdfFn& pdf) {
  return sphere_quadrature([&](const vec3& d) { return vec3(pdf(d)); }, 640, 1201).x;
}

TEST(EnvironmentSampling, PdfIntegratesToOne) {
  const RgbImage map = test_map();
  for (float deg : {0.0f, 37.0f}) {
    const EnvironmentLight l = EnvironmentLight::image(map, 1, deg);
    EXPECT_NEAR(pdf_integral([&](const vec3& d) { return l.pdf(d); }), 1.0, 3e-3) << deg;
    EXPECT_GT(std::abs(pdf_integral(without_sin_theta(l)) - 1.0), 0.05) << "the control should not integrate to 1";
  }
  EXPECT_NEAR(pdf_integral([](const vec3& d) { return EnvironmentLight::uniform(vec3(1)).pdf(d); }), 1.0, 1e-3);
}

TEST(EnvironmentSampling, SampleReturnsPdfAndRadianceOfItsDirection) {
  const EnvironmentLight l = EnvironmentLight::image(test_map(), 2.0f, 37.0f);
  Pcg32 rng(5, 6);
  const int n = 100000;
  int mismatched = 0, zero = 0, unlit = 0;
  for (int k = 0; k < n; ++k) {
    const EnvironmentSample s = l.sample({rng.next_float(), rng.next_float()});
    if (s.pdf == 0.0f) {
      ++zero;
      continue;
    }
    ASSERT_NEAR(glm::length(s.direction), 1.0f, 1e-5f);
    expect_vec_near(s.radiance, l.eval(s.direction), 1e-3f * (1.0f + max_component(s.radiance)), "radiance");
    // Inside a black cell's interior the bilinear radiance is 0 while the
    // cell's density (from its lit neighbours' footprint) is not: rare, unbiased.
    if (luminance(s.radiance) == 0.0f) ++unlit;
    // A sample within rounding of a cell edge may be looked up in the next cell.
    if (std::abs(l.pdf(s.direction) - s.pdf) > 1e-3f * s.pdf) ++mismatched;
  }
  EXPECT_LE(mismatched, n / 10000);
  EXPECT_LE(zero, 2);
  EXPECT_LE(unlit, n / 200);
}

/// Pearson's χ² of `n` samples binned over (u, v) of their direction (the
/// unrotated equirect grid) against the counts `pdf` predicts; bins expecting
/// fewer than 5 are pooled. Returns the Wilson–Hilferty z score (≈ N(0,1) if
/// the samples follow pdf). A sample in a bin of zero expectation fails at once.
double chi_square_z(const std::vector<vec3>& dirs, const PdfFn& pdf, bool renormalise) {
  constexpr int nu = 24, nv = 12, sub = 32;
  std::vector<double> expected(nu * nv, 0.0), observed(nu * nv, 0.0);
  for (const vec3& d : dirs) {
    const vec2 uv = equirect_uv(d);
    const int bu = std::min(int(uv.x * nu), nu - 1), bv = std::min(int(uv.y * nv), nv - 1);
    observed[size_t(bv * nu + bu)] += 1.0;
  }
  double total = 0.0;
  for (int bv = 0; bv < nv; ++bv)
    for (int bu = 0; bu < nu; ++bu) {
      double e = 0.0;
      for (int sv = 0; sv < sub; ++sv)
        for (int su = 0; su < sub; ++su) {
          const double u = (bu + (su + 0.5) / sub) / nu, v = (bv + (sv + 0.5) / sub) / nv;
          const vec3 d = equirect_direction(vec2(float(u), float(v)));
          e += double(pdf(d)) * std::sin(kPiD * v);
        }
      expected[size_t(bv * nu + bu)] = e * 2.0 * kPiD * kPiD / (double(nu) * nv * sub * sub);
      total += expected[size_t(bv * nu + bu)];
    }
  const double scale = double(dirs.size()) / (renormalise ? total : 1.0);
  double chi2 = 0.0, pooled_e = 0.0, pooled_o = 0.0;
  int bins = 0;
  for (size_t b = 0; b < expected.size(); ++b) {
    const double e = expected[b] * scale;
    if (e == 0.0 && observed[b] > 0.0) return 1e9;
    if (e < 5.0) {
      pooled_e += e, pooled_o += observed[b];
      continue;
    }
    chi2 += (observed[b] - e) * (observed[b] - e) / e, ++bins;
  }
  if (pooled_e >= 5.0) chi2 += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e, ++bins;
  const double k = bins - 1;
  return (std::cbrt(chi2 / k) - (1.0 - 2.0 / (9.0 * k))) / std::sqrt(2.0 / (9.0 * k));
}

std::vector<vec3> sample_directions(const EnvironmentLight& l, int n, uint64_t seed) {
  Pcg32 rng(seed, 1);
  std::vector<vec3> dirs;
  for (int k = 0; k < n; ++k) {
    const EnvironmentSample s = l.sample({rng.next_float(), rng.next_float()});
    if (s.pdf > 0.0f) dirs.push_back(s.direction);
  }
  return dirs;
}

TEST(EnvironmentSampling, ChiSquareSamplesFollowPdf) {
  const RgbImage map = test_map();
  for (float deg : {0.0f, 37.0f}) {
    const EnvironmentLight l = EnvironmentLight::image(map, 1, deg);
    const auto dirs = sample_directions(l, 200000, 17);
    const double z = chi_square_z(dirs, [&](const vec3& d) { return l.pdf(d); }, false);
    EXPECT_LT(z, 4.0) << "rotation " << deg;
    const double z_control = chi_square_z(dirs, without_sin_theta(l), true);
    EXPECT_GT(z_control, 10.0) << "the control (no sin θ) should be rejected, rotation " << deg;
  }
  const EnvironmentLight u = EnvironmentLight::uniform(vec3(1));
  EXPECT_LT(chi_square_z(sample_directions(u, 200000, 19), [&](const vec3& d) { return u.pdf(d); }, false), 4.0);
}

struct Estimate {
  dvec3 mean, stderr_;
};

Estimate estimate_integral(const EnvironmentLight& l, const PdfFn& pdf, int n, uint64_t seed) {
  Pcg32 rng(seed, 3);
  dvec3 sum(0.0), sum2(0.0);
  for (int k = 0; k < n; ++k) {
    const EnvironmentSample s = l.sample({rng.next_float(), rng.next_float()});
    if (s.pdf == 0.0f) continue;
    const dvec3 x = dvec3(l.eval(s.direction)) / double(pdf(s.direction));
    sum += x, sum2 += x * x;
  }
  const dvec3 mean = sum / double(n);
  return {mean, glm::sqrt(glm::max(sum2 / double(n) - mean * mean, dvec3(0.0)) / double(n))};
}

TEST(EnvironmentSampling, EstimatorMatchesQuadratureOfTheMap) {
  const RgbImage map = test_map();
  for (float deg : {0.0f, 37.0f}) {
    const EnvironmentLight l = EnvironmentLight::image(map, 1.5f, deg);
    const dvec3 q = sphere_quadrature([&](const vec3& d) { return l.eval(d); }, 512, 1024);
    const Estimate e = estimate_integral(l, [&](const vec3& d) { return l.pdf(d); }, 400000, 23);
    const Estimate bad = estimate_integral(l, without_sin_theta(l), 400000, 23);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(e.mean[c], q[c], 4.0 * e.stderr_[c] + 1e-4 * q[c]) << "channel " << c << " rotation " << deg;
      EXPECT_LT(e.stderr_[c], 0.01 * q[c]) << "importance sampling should be efficient here";
      EXPECT_GT(std::abs(bad.mean[c] - q[c]), 10.0 * bad.stderr_[c]) << "the control should be biased";
    }
    // The mean radiance for light selection, computed in closed form, agrees with the quadrature.
    const vec3 avg = l.average_radiance();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(avg[c], q[c] / (4.0 * kPiD), 1e-3 * q[c] / (4.0 * kPiD));
    EXPECT_NEAR(l.power(2.0f), 4.0 * kPiD * kPiD * 4.0 * luminance(avg), 1e-3 * l.power(2.0f));
  }
}

TEST(EnvironmentSampling, EveryLitDirectionHasNonzeroPdf) {
  // One hot texel with black all around: its bilinear footprint reaches into
  // the eight neighbouring cells, which must be sampled too.
  const auto map = make_map(16, 8, [](int i, int j) { return i == 5 && j == 3 ? vec3(1.0f) : vec3(0.0f); });
  const EnvironmentLight l = EnvironmentLight::image(map, 1, 12.5f);
  int lit = 0;
  for (int t = 0; t < 400; ++t)
    for (int p = 0; p < 800; ++p) {
      const vec3 d = equirect_direction({(p + 0.5f) / 800, (t + 0.5f) / 400});
      if (luminance(l.eval(d)) > 0.0f) {
        ++lit;
        ASSERT_GT(l.pdf(d), 0.0f) << "lit but never sampled at t=" << t << " p=" << p;
      }
    }
  EXPECT_GT(lit, 400 * 800 * 3 / 128);  // the footprint is 2×2 cells' worth of 128
  // And the estimator is unbiased on it.
  const dvec3 q = sphere_quadrature([&](const vec3& d) { return l.eval(d); }, 1024, 2048);
  const Estimate e = estimate_integral(l, [&](const vec3& d) { return l.pdf(d); }, 200000, 29);
  EXPECT_NEAR(e.mean.x, q.x, 4.0 * e.stderr_.x + 1e-4 * q.x);
}

TEST(EnvironmentSampling, BlackMapSamplesNothing) {
  const EnvironmentLight l = EnvironmentLight::image(make_map(4, 2, [](int, int) { return vec3(0.0f); }), 1, 0);
  EXPECT_TRUE(l.is_black());
  EXPECT_FALSE(l.is_uniform());
  const EnvironmentSample s = l.sample({0.3f, 0.6f});
  EXPECT_EQ(s.pdf, 0.0f);
  EXPECT_EQ(l.pdf({0, 0, 1}), 0.0f);
  EXPECT_EQ(l.power(1.0f), 0.0);
  EXPECT_TRUE(EnvironmentLight::image(test_map(), 0.0f, 0).is_black());
  EXPECT_TRUE(EnvironmentLight().is_black());
  EXPECT_EQ(EnvironmentLight().eval({0, 1, 0}), vec3(0.0f));
}

// ---------------------------------------------------------------------------
// A uniform environment, and which of its two sampling modes suits a diffuse surface.

TEST(EnvironmentUniform, ConstantRadianceUniformSphereAndCosineModes) {
  const vec3 L(0.5f, 1.0f, 2.0f);
  const EnvironmentLight l = EnvironmentLight::uniform(L);
  EXPECT_TRUE(l.is_uniform());
  EXPECT_FALSE(l.is_black());
  EXPECT_EQ(l.eval({0.3f, -0.2f, 0.9f}), L);
  expect_vec_near(l.average_radiance(), L, 1e-6f, "average");
  const vec3 n = glm::normalize(vec3(0.3f, 0.8f, -0.5f));
  Pcg32 rng(9, 9);
  for (int k = 0; k < 1000; ++k) {
    const vec2 u(rng.next_float(), rng.next_float());
    const EnvironmentSample s = l.sample(u);
    EXPECT_NEAR(glm::length(s.direction), 1.0f, 1e-5f);
    EXPECT_FLOAT_EQ(s.pdf, 1.0f / (4.0f * kPi));
    EXPECT_EQ(s.radiance, L);
    const EnvironmentSample c = l.sample_cosine(u, n);
    EXPECT_NEAR(glm::length(c.direction), 1.0f, 1e-5f);
    EXPECT_GE(glm::dot(c.direction, n), -1e-6f);
    EXPECT_NEAR(c.pdf, EnvironmentLight::pdf_cosine(c.direction, n), 1e-6f);
    EXPECT_NEAR(c.pdf, glm::dot(c.direction, n) / kPi, 1e-5f);
  }
  EXPECT_THROW((void)EnvironmentLight::uniform(vec3(1, -1, 1)), InputError);
}

/// Reflected radiance off a white Lambertian surface with normal n under a
/// uniform sky L, optionally with the half-space x > 0 blocked (a wall):
/// f = (1/π) L cos θ V. One sample of each mode; mean and variance per sample.
struct Moments {
  double mean, variance;
};

Moments diffuse_probe(bool cosine, bool wall, int n_samples) {
  const EnvironmentLight l = EnvironmentLight::uniform(vec3(1.0f));
  const vec3 n = glm::normalize(vec3(0.2f, 1.0f, 0.1f));
  Pcg32 rng(cosine ? 41 : 43, wall ? 1 : 2);
  double sum = 0.0, sum2 = 0.0;
  for (int k = 0; k < n_samples; ++k) {
    const vec2 u(rng.next_float(), rng.next_float());
    const EnvironmentSample s = cosine ? l.sample_cosine(u, n) : l.sample(u);
    const float cos_theta = glm::dot(s.direction, n);
    double x = 0.0;
    if (s.pdf > 0.0f && cos_theta > 0.0f && !(wall && s.direction.x > 0.0f))
      x = double(s.radiance.x) * cos_theta * kInvPi / s.pdf;
    sum += x, sum2 += x * x;
  }
  const double mean = sum / n_samples;
  return {mean, sum2 / n_samples - mean * mean};
}

TEST(EnvironmentUniform, CosineSamplingHasLessVarianceOnADiffuseSurface) {
  constexpr int n = 200000;
  for (bool wall : {false, true}) {
    const Moments sphere = diffuse_probe(false, wall, n), cosine = diffuse_probe(true, wall, n);
    std::cout << (wall ? "half-blocked" : "open") << " sky, variance per sample: uniform sphere " << sphere.variance
              << ", cosine " << cosine.variance << " (means " << sphere.mean << ", " << cosine.mean << ")\n";
    EXPECT_NEAR(sphere.mean, cosine.mean, 4.0 * std::sqrt((sphere.variance + cosine.variance) / n));
    EXPECT_LT(cosine.variance, 0.5 * sphere.variance);
    if (!wall) {
      EXPECT_NEAR(cosine.mean, 1.0, 1e-5);  // L · (1/π) ∫ cos dω = L, and every sample says exactly that
      EXPECT_LT(cosine.variance, 1e-8);
      EXPECT_NEAR(sphere.variance, 5.0 / 3.0, 0.05);  // E[(4 cos θ)²] over the sphere − 1 = 8/3 − 1
    }
  }
}

// ---------------------------------------------------------------------------
// Arguments.

TEST(EnvironmentArguments, BadValuesNameTheirField) {
  const RgbImage map = test_map();
  const auto field_of = [](auto&& fn) -> std::string {
    try {
      fn();
    } catch (const InputError& e) {
      EXPECT_EQ(e.kind(), InputError::Kind::Invalid);
      return e.field();
    }
    return "(accepted)";
  };
  EXPECT_EQ(field_of([&] { (void)EnvironmentLight::image(map, -1.0f, 0, "config.environment"); }),
            "config.environment.strength");
  EXPECT_EQ(field_of([&] { (void)EnvironmentLight::image(map, NAN, 0, "config.environment"); }),
            "config.environment.strength");
  EXPECT_EQ(field_of([&] { (void)EnvironmentLight::image(map, 1e38f, 0, "config.environment"); }),
            "config.environment.strength");
  EXPECT_EQ(field_of([&] { (void)EnvironmentLight::image(map, 1.0f, INFINITY, "config.environment"); }),
            "config.environment.rotation_deg");
  RgbImage bad = map;
  bad.rgb[5] = -1.0f;
  EXPECT_EQ(field_of([&] { (void)EnvironmentLight::image(bad, 1.0f, 0, "config.environment"); }),
            "config.environment.image");
  bad.rgb[5] = NAN;
  EXPECT_EQ(field_of([&] { (void)EnvironmentLight::image(bad, 1.0f, 0, "config.environment"); }),
            "config.environment.image");
  EXPECT_EQ(field_of([&] { (void)EnvironmentLight::image(RgbImage{}, 1.0f, 0, "config.environment"); }),
            "config.environment.image");
  EXPECT_EQ(field_of([&] { (void)EnvironmentLight::uniform(vec3(NAN), "config.environment.radiance"); }),
            "config.environment.radiance");
}

}  // namespace
}  // namespace tessera
