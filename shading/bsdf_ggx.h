#pragma once
/// The Trowbridge-Reitz (GGX) microfacet distribution, isotropic, in the
/// local shading frame (z = normal): the NDF, Smith masking-shadowing in its
/// height-correlated form (Heitz 2014, "Understanding the masking-shadowing
/// function", eq. 99: G2 = 1 / (1 + Λ(wo) + Λ(wi))), and sampling of the
/// distribution of visible normals (Heitz 2018, "Sampling the GGX
/// distribution of visible normals", JCGT 7(4)), whose pdf is exact and
/// cheap so MIS weights are consistent.
#include "core/math.h"

namespace tessera::ggx {

/// Below this α the lobe is treated as a perfect mirror/refractor (a delta):
/// a GGX peak that narrow cannot be hit by light sampling, only by BSDF sampling.
inline constexpr float kSmoothAlpha = 1e-3f;

/// glTF's perceptual roughness → GGX α (callers treat α < kSmoothAlpha as a delta).
[[nodiscard]] inline float alpha_from_roughness(float roughness) {
  const float r = glm::clamp(roughness, 0.0f, 1.0f);
  return r * r;
}

struct Distribution {
  float alpha;

  /// D(h): microfacet normals per unit solid angle per unit projected area; ∫ D(h) h.z dω = 1.
  [[nodiscard]] float D(const vec3& h) const {
    const float c2 = h.z * h.z;
    if (!(h.z > 0.0f)) return 0.0f;
    const float a2 = alpha * alpha;
    const float d = c2 * (a2 - 1.0f) + 1.0f;
    return a2 / (kPi * d * d);
  }

  /// Smith Λ(w) for GGX.
  [[nodiscard]] float lambda(const vec3& w) const {
    const float c2 = w.z * w.z;
    if (c2 <= 0.0f) return kInfinity;
    const float tan2 = std::max(0.0f, 1.0f - c2) / c2;
    return 0.5f * (std::sqrt(1.0f + alpha * alpha * tan2) - 1.0f);
  }

  [[nodiscard]] float G1(const vec3& w) const { return 1.0f / (1.0f + lambda(w)); }
  /// Height-correlated masking-shadowing.
  [[nodiscard]] float G2(const vec3& wo, const vec3& wi) const { return 1.0f / (1.0f + lambda(wo) + lambda(wi)); }

  /// Density of visible normals seen from `wo` (wo.z > 0): G1(wo) max(0, wo·h) D(h) / wo.z.
  [[nodiscard]] float visible_pdf(const vec3& wo, const vec3& h) const {
    const float c = glm::dot(wo, h);
    if (!(c > 0.0f) || !(wo.z > 0.0f)) return 0.0f;
    return G1(wo) * c * D(h) / wo.z;
  }

  /// A visible normal for `wo` (wo.z > 0), Heitz 2018 listing 1.
  [[nodiscard]] vec3 sample_visible(const vec3& wo, vec2 u) const {
    // Stretch the view vector to the hemisphere configuration (α = 1).
    const vec3 vh = glm::normalize(vec3(alpha * wo.x, alpha * wo.y, wo.z));
    const float lensq = vh.x * vh.x + vh.y * vh.y;
    const vec3 t1 = lensq > 0.0f ? vec3(-vh.y, vh.x, 0.0f) / std::sqrt(lensq) : vec3(1.0f, 0.0f, 0.0f);
    const vec3 t2 = glm::cross(vh, t1);
    // A point on the disk, warped onto the visible half of it.
    const float r = std::sqrt(u.x);
    const float phi = 2.0f * kPi * u.y;
    const float p1 = r * std::cos(phi);
    float p2 = r * std::sin(phi);
    const float s = 0.5f * (1.0f + vh.z);
    p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * p2;
    const vec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * vh;
    // Back to the ellipsoid configuration.
    return glm::normalize(vec3(alpha * nh.x, alpha * nh.y, std::max(1e-6f, nh.z)));
  }
};

/// Schlick's Fresnel approximation.
[[nodiscard]] inline float schlick_weight(float cos_theta) {
  const float m = glm::clamp(1.0f - cos_theta, 0.0f, 1.0f);
  const float m2 = m * m;
  return m2 * m2 * m;
}
[[nodiscard]] inline vec3 schlick(const vec3& f0, float cos_theta) {
  return f0 + (vec3(1.0f) - f0) * schlick_weight(cos_theta);
}
[[nodiscard]] inline float schlick(float f0, float cos_theta) { return f0 + (1.0f - f0) * schlick_weight(cos_theta); }
/// With a reflectance at grazing other than 1 (KHR_materials_specular's F90).
[[nodiscard]] inline vec3 schlick(const vec3& f0, float f90, float cos_theta) {
  return f0 + (vec3(f90) - f0) * schlick_weight(cos_theta);
}

[[nodiscard]] inline vec3 reflect(const vec3& wo, const vec3& h) { return 2.0f * glm::dot(wo, h) * h - wo; }

}  // namespace tessera::ggx
