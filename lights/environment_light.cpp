#include "lights/environment_light.h"

#include "core/input_error.h"
#include "sampling/warp.h"

#include <cmath>

namespace tessera {
namespace {

constexpr float kInv4Pi = 0.25f * kInvPi;

vec3 uniform_sphere(vec2 u) {
  const float z = 1.0f - 2.0f * u.x;
  const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  const float phi = 2.0f * kPi * u.y;
  return vec3(r * std::cos(phi), r * std::sin(phi), z);
}

/// One pass of the cell-mean filter: the mean of the linear interpolation
/// between texel centres over one cell is (t[−1] + 6 t[0] + t[+1]) / 8.
/// `wrap` joins the ends (u), otherwise they are clamped (v).
void cell_mean_1d(const float* in, float* out, size_t n, size_t stride, bool wrap) {
  for (size_t k = 0; k < n; ++k) {
    const size_t lo = k > 0 ? k - 1 : (wrap ? n - 1 : 0);
    const size_t hi = k + 1 < n ? k + 1 : (wrap ? 0 : n - 1);
    out[k * stride] = 0.125f * in[lo * stride] + 0.75f * in[k * stride] + 0.125f * in[hi * stride];
  }
}

}  // namespace

EnvironmentLight EnvironmentLight::uniform(vec3 radiance, const std::string& field) {
  if (!is_finite(radiance) || glm::any(glm::lessThan(radiance, vec3(0.0f))))
    throw InputError(InputError::Kind::Invalid, field, "expected finite radiance >= 0 in each channel");
  EnvironmentLight l;
  l.radiance_ = radiance;
  l.average_ = radiance;
  l.black_ = max_component(radiance) == 0.0f;
  return l;
}

EnvironmentLight EnvironmentLight::image(const RgbImage& map, float strength, float rotation_deg,
                                         const std::string& field) {
  if (!std::isfinite(strength) || strength < 0.0f)
    throw InputError(InputError::Kind::Invalid, field + ".strength", "expected a finite number >= 0");
  if (!std::isfinite(rotation_deg))
    throw InputError(InputError::Kind::Invalid, field + ".rotation_deg", "expected a finite number of degrees");
  if (map.width <= 0 || map.height <= 0 || map.rgb.size() != size_t(map.width) * size_t(map.height) * 3)
    throw InputError(InputError::Kind::Invalid, field + ".image", "the map has no pixels or the wrong size");

  EnvironmentLight l;
  l.width_ = uint32_t(map.width);
  l.height_ = uint32_t(map.height);
  const size_t w = l.width_, h = l.height_, n = w * h;
  l.rotation_deg_ = rotation_deg;
  const double turns = double(rotation_deg) / 360.0;
  l.u_offset_ = float(turns - std::floor(turns));
  if (l.u_offset_ >= 1.0f) l.u_offset_ = 0.0f;
  // From u_offset_, not rotation_deg: sample() and eval() then agree for any angle.
  l.rotation_rad_ = 2.0f * kPi * l.u_offset_;

  l.texels_.resize(n * 3);
  bool black = true;
  for (size_t k = 0; k < n * 3; ++k) {
    const float t = map.rgb[k];
    if (!std::isfinite(t) || t < 0.0f)
      throw InputError(InputError::Kind::Invalid, field + ".image", "texels must be finite and >= 0");
    const float s = t * strength;
    if (!std::isfinite(s))
      throw InputError(InputError::Kind::Invalid, field + ".strength", "overflows the map's radiance");
    l.texels_[k] = s;
    black = black && s == 0.0f;
  }
  l.black_ = black;

  // The sampling density of cell (i, j) is the exact mean over the cell of
  // the bilinear reconstruction's luminance (luminance is linear in RGB, so
  // filtering it is filtering the lookups), times sin θ at the row's centre.
  // A nonnegative continuous function with zero mean on a cell is zero on the
  // whole cell, so every direction with nonzero radiance gets a nonzero pdf;
  // unlike a max over the 3×3 footprint it does not widen a one-texel sun's
  // sampling to nine cells.
  std::vector<float> lum(n), tmp(n);
  for (size_t k = 0; k < n; ++k) lum[k] = luminance(vec3(l.texels_[3 * k], l.texels_[3 * k + 1], l.texels_[3 * k + 2]));
  for (size_t j = 0; j < h; ++j) cell_mean_1d(&lum[j * w], &tmp[j * w], w, 1, true);
  for (size_t i = 0; i < w; ++i) cell_mean_1d(&tmp[i], &lum[i], h, w, false);
  for (size_t j = 0; j < h; ++j) {
    const float sin_theta = std::sin(kPi * (float(j) + 0.5f) / float(h));
    for (size_t i = 0; i < w; ++i) lum[j * w + i] *= sin_theta;
  }
  l.dist_ = Distribution2D(std::move(lum), l.width_, l.height_);

  // Mean radiance, exactly for the bilinear map: integrating over u first
  // leaves, at each θ, the linear interpolation of the rows' means between
  // row centres (constant beyond the first and last), and ∫ (a + b θ) sin θ dθ
  // has a closed form.
  std::vector<dvec3> row_mean(h, dvec3(0.0));
  for (size_t j = 0; j < h; ++j) {
    for (size_t i = 0; i < w; ++i) row_mean[j] += dvec3(l.texel(int(i), int(j)));
    row_mean[j] /= double(w);
  }
  const double pi = double(kPi), dt = pi / double(h);
  const auto theta_c = [&](size_t j) { return (double(j) + 0.5) * dt; };
  dvec3 sum = row_mean[0] * (1.0 - std::cos(theta_c(0))) + row_mean[h - 1] * (std::cos(theta_c(h - 1)) + 1.0);
  for (size_t j = 0; j + 1 < h; ++j) {
    const double ta = theta_c(j), tb = theta_c(j + 1);
    const double m0 = std::cos(ta) - std::cos(tb);                   // ∫ sin θ
    const double m1 = -dt * std::cos(tb) + std::sin(tb) - std::sin(ta);  // ∫ (θ − ta) sin θ
    sum += row_mean[j] * m0 + (row_mean[j + 1] - row_mean[j]) * (m1 / dt);
  }
  sum *= 2.0 * pi;  // ∫ dφ
  l.average_ = vec3(sum / (4.0 * double(kPi)));
  return l;
}

EnvironmentSample EnvironmentLight::sample(vec2 u) const {
  if (is_uniform()) return {uniform_sphere(u), radiance_, kInv4Pi};
  const Distribution2DSample s = dist_.sample(u);
  const float theta = kPi * s.uv.y;
  const float sin_theta = std::sin(theta);
  // R_y(a) applied to the map's direction at s.uv: φ decreases by a.
  const float phi = 2.0f * kPi * s.uv.x - rotation_rad_;
  const vec3 d(sin_theta * std::sin(phi), std::cos(theta), -sin_theta * std::cos(phi));
  if (s.pdf == 0.0f || sin_theta <= 0.0f) return {d, vec3(0.0f), 0.0f};
  return {d, lookup(s.uv), s.pdf / (2.0f * kPi * kPi * sin_theta)};
}

float EnvironmentLight::pdf(const vec3& d) const {
  if (is_uniform()) return kInv4Pi;
  const float r_xz = std::sqrt(d.x * d.x + d.z * d.z);
  const float len = std::sqrt(r_xz * r_xz + d.y * d.y);
  if (!(r_xz > 0.0f) || !(len > 0.0f)) return 0.0f;  // a pole: measure zero, and the Jacobian is infinite
  const float sin_theta = r_xz / len;
  return dist_.pdf(map_uv(d)) / (2.0f * kPi * kPi * sin_theta);
}

EnvironmentSample EnvironmentLight::sample_cosine(vec2 u, const vec3& n) const {
  vec3 t, b;
  make_onb(n, t, b);
  const vec3 local = sample_cosine_hemisphere(u);
  const vec3 d = glm::normalize(local.x * t + local.y * b + local.z * n);
  return {d, eval(d), pdf_cosine(d, n)};
}

}  // namespace tessera
