#pragma once
/// A dielectric interface (KHR_materials_transmission): exact Fresnel
/// reflection plus transmission, smooth (delta) or rough (GGX, Walter et al.
/// 2007, "Microfacet models for refraction through rough surfaces", sampled
/// with visible normals as pbrt-v4's DielectricBxDF does). Thin-walled
/// materials (glTF's default without KHR_materials_volume) transmit without
/// bending: the transmitted direction is the reflected one mirrored through
/// the surface plane.
///
/// Local frame: z is the shading normal on the side of wo, so wo.z > 0;
/// `eta` is the index of the far side over that of wo's side.
#include "shading/bsdf_ggx.h"
#include "shading/bsdf_sample.h"

namespace tessera {

/// Unpolarised Fresnel reflectance of a dielectric interface for cos θi > 0.
[[nodiscard]] inline float fresnel_dielectric(float cos_i, float eta) {
  cos_i = glm::clamp(cos_i, 0.0f, 1.0f);
  const float sin2_i = 1.0f - cos_i * cos_i;
  const float sin2_t = sin2_i / (eta * eta);
  if (sin2_t >= 1.0f) return 1.0f;  // total internal reflection
  const float cos_t = std::sqrt(std::max(0.0f, 1.0f - sin2_t));
  const float r_parl = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  const float r_perp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return 0.5f * (r_parl * r_parl + r_perp * r_perp);
}

/// Refracts `wo` (on the side `n` points to) through the interface; false on total internal reflection.
[[nodiscard]] inline bool refract(const vec3& wo, const vec3& n, float eta, vec3& wt) {
  const float cos_i = glm::dot(n, wo);
  const float sin2_i = std::max(0.0f, 1.0f - cos_i * cos_i);
  const float sin2_t = sin2_i / (eta * eta);
  if (sin2_t >= 1.0f) return false;
  const float cos_t = std::sqrt(std::max(0.0f, 1.0f - sin2_t));
  wt = -wo / eta + (cos_i / eta - cos_t) * n;
  return true;
}

struct DielectricLobe {
  float alpha;  ///< GGX α; below ggx::kSmoothAlpha the interface is smooth
  float eta;
  bool thin;
  vec3 tint;  ///< transmitted light is multiplied by it (glTF: the base colour)

  [[nodiscard]] bool smooth() const { return alpha < ggx::kSmoothAlpha; }

  /// f(wo, wi) (without the cosine), zero for a smooth interface.
  [[nodiscard]] vec3 eval(const vec3& wo, const vec3& wi) const {
    if (smooth() || !(wo.z > 0.0f) || wi.z == 0.0f) return vec3(0.0f);
    const ggx::Distribution d{alpha};
    if (wi.z > 0.0f || thin) {
      const vec3 wr = wi.z > 0.0f ? wi : vec3(wi.x, wi.y, -wi.z);
      vec3 h = wo + wr;
      if (glm::dot(h, h) == 0.0f) return vec3(0.0f);
      h = glm::normalize(h);
      const float F = fresnel_dielectric(glm::dot(wo, h), eta);
      const float v = d.D(h) * d.G2(wo, wr) / (4.0f * wo.z * wr.z);
      return wi.z > 0.0f ? vec3(F * v) : tint * ((1.0f - F) * v);
    }
    // Refraction: generalised half vector, facing the wo side.
    vec3 h = wi * eta + wo;
    if (glm::dot(h, h) == 0.0f) return vec3(0.0f);
    h = glm::normalize(h);
    if (h.z < 0.0f) h = -h;
    const float dot_o = glm::dot(wo, h), dot_i = glm::dot(wi, h);
    if (!(dot_o > 0.0f) || !(dot_i < 0.0f)) return vec3(0.0f);  // back-facing microfacet
    const float F = fresnel_dielectric(dot_o, eta);
    const float denom = dot_i + dot_o / eta;
    const float ft = d.D(h) * (1.0f - F) * d.G2(wo, wi) *
                     std::abs(dot_i * dot_o / (wi.z * wo.z * denom * denom)) / (eta * eta);
    return tint * ft;
  }

  /// Solid-angle pdf of sample() returning wi (zero for a smooth interface).
  [[nodiscard]] float pdf(const vec3& wo, const vec3& wi) const {
    if (smooth() || !(wo.z > 0.0f) || wi.z == 0.0f) return 0.0f;
    const ggx::Distribution d{alpha};
    if (wi.z > 0.0f || thin) {
      const vec3 wr = wi.z > 0.0f ? wi : vec3(wi.x, wi.y, -wi.z);
      vec3 h = wo + wr;
      if (glm::dot(h, h) == 0.0f) return 0.0f;
      h = glm::normalize(h);
      const float dot_o = glm::dot(wo, h);
      if (!(dot_o > 0.0f)) return 0.0f;
      const float F = fresnel_dielectric(dot_o, eta);
      const float p = d.visible_pdf(wo, h) / (4.0f * dot_o);
      return p * (wi.z > 0.0f ? F : 1.0f - F);
    }
    vec3 h = wi * eta + wo;
    if (glm::dot(h, h) == 0.0f) return 0.0f;
    h = glm::normalize(h);
    if (h.z < 0.0f) h = -h;
    const float dot_o = glm::dot(wo, h), dot_i = glm::dot(wi, h);
    if (!(dot_o > 0.0f) || !(dot_i < 0.0f)) return 0.0f;
    const float F = fresnel_dielectric(dot_o, eta);
    const float denom = dot_i + dot_o / eta;
    const float dwh_dwi = std::abs(dot_i) / (denom * denom);
    return d.visible_pdf(wo, h) * dwh_dwi * (1.0f - F);
  }

  /// Chooses reflection or transmission with probability F : 1 − F.
  [[nodiscard]] bool sample(const vec3& wo, float u_lobe, vec2 u, BsdfSample& s) const {
    if (!(wo.z > 0.0f)) return false;
    if (smooth()) {
      const float F = fresnel_dielectric(wo.z, eta);
      s.delta = true;
      if (u_lobe < F) {
        s.wi = vec3(-wo.x, -wo.y, wo.z);
        s.pdf = F;
        s.weight = vec3(1.0f);  // F·(1/cos)·cos / F
        s.transmit = false;
        return true;
      }
      s.transmit = true;
      s.pdf = 1.0f - F;
      if (thin) {
        s.wi = -wo;
        s.weight = tint;
        return true;
      }
      if (!refract(wo, vec3(0.0f, 0.0f, 1.0f), eta, s.wi)) return false;
      s.weight = tint / (eta * eta);  // radiance is compressed into the denser medium's smaller solid angle
      return true;
    }
    const ggx::Distribution d{alpha};
    const vec3 h = d.sample_visible(wo, u);
    const float dot_o = glm::dot(wo, h);
    if (!(dot_o > 0.0f)) return false;
    const float F = fresnel_dielectric(dot_o, eta);
    s.delta = false;
    if (u_lobe < F || (!thin && F >= 1.0f)) {
      s.wi = ggx::reflect(wo, h);
      if (!(s.wi.z > 0.0f)) return false;
      s.transmit = false;
    } else if (thin) {
      const vec3 wr = ggx::reflect(wo, h);
      if (!(wr.z > 0.0f)) return false;
      s.wi = vec3(wr.x, wr.y, -wr.z);
      s.transmit = true;
    } else {
      if (!refract(wo, h, eta, s.wi) || !(s.wi.z < 0.0f)) return false;
      s.transmit = true;
    }
    s.pdf = pdf(wo, s.wi);
    if (!(s.pdf > 0.0f)) return false;
    s.weight = eval(wo, s.wi) * (std::abs(s.wi.z) / s.pdf);
    return true;
  }
};

}  // namespace tessera
