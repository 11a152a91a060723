#pragma once
/// KHR_materials_sheen's lobe, the Khronos BRDF appendix form: f =
/// sheenColor · D(h) · V(wo, wi) with the "Charlie" distribution (Estevez &
/// Kulla 2017, "Production Friendly Microfacet Sheen BRDF")
///   D(h) = (2 + 1/α) sin^(1/α) θh / 2π,  α = sheenRoughness²,
/// and Neubelt & Pettineo's visibility (2013) V = 1 / (4 (μi + μo − μi μo)).
/// The lobe is broad and peaks at grazing angles: it is sampled uniformly
/// over the hemisphere. SheenAlbedo tabulates its directional albedo, by
/// which the layer beneath is dimmed (albedo scaling, as the appendix does).
#include "core/math.h"

#include <cmath>

namespace tessera::sheen {

/// α below this is clamped: sin^(1/α) would underflow to a lobe of nothing.
inline constexpr float kMinAlpha = 1e-3f;

[[nodiscard]] inline float alpha_from_roughness(float roughness) {
  const float r = glm::clamp(roughness, 0.0f, 1.0f);
  return std::max(r * r, kMinAlpha);
}

/// f / sheenColor for unit local directions above the surface.
[[nodiscard]] inline float eval(float alpha, const vec3& wo, const vec3& wi) {
  if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return 0.0f;
  const vec3 h = glm::normalize(wo + wi);
  const float inv = 1.0f / alpha;
  const float sin2 = std::max(0.0f, 1.0f - h.z * h.z);
  const float d = (2.0f + inv) * std::pow(sin2, 0.5f * inv) * (0.5f * kInvPi);
  const float v = 1.0f / (4.0f * (wi.z + wo.z - wi.z * wo.z));
  return d * v;
}

/// Uniform over the upper hemisphere.
[[nodiscard]] inline vec3 sample(vec2 u) {
  const float z = u.x;
  const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  const float phi = 2.0f * kPi * u.y;
  return vec3(r * std::cos(phi), r * std::sin(phi), z);
}
[[nodiscard]] inline float pdf(const vec3& wi) { return wi.z > 0.0f ? 0.5f * kInvPi : 0.0f; }

}  // namespace tessera::sheen

namespace tessera {

/// Directional albedo of the sheen lobe (sheenColor = 1), E(μ, α) =
/// ∫ f cos θi dωi, tabulated once over μ and sheenRoughness (bilinear).
class SheenAlbedo {
 public:
  static constexpr int kMu = 32;
  static constexpr int kRoughness = 32;

  /// The process-wide table (built on first use, thread-safe); a render
  /// builds it before its timed loop when a scene has sheen.
  [[nodiscard]] static const SheenAlbedo& get();
  [[nodiscard]] static bool built();

  [[nodiscard]] float E(float mu, float roughness) const {
    const float x = glm::clamp(mu, 0.0f, 1.0f) * float(kMu - 1);
    const float y = glm::clamp(roughness, 0.0f, 1.0f) * float(kRoughness - 1);
    const int i = std::min(int(x), kMu - 2), j = std::min(int(y), kRoughness - 2);
    const float tx = x - float(i), ty = y - float(j);
    return (1 - ty) * ((1 - tx) * e_[j][i] + tx * e_[j][i + 1]) + ty * ((1 - tx) * e_[j + 1][i] + tx * e_[j + 1][i + 1]);
  }

 private:
  SheenAlbedo();
  float e_[kRoughness][kMu];
};

}  // namespace tessera
