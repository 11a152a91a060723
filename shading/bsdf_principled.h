#pragma once
/// glTF's metallic-roughness BRDF (glTF 2.0 spec, appendix B): a GGX
/// specular lobe with Schlick Fresnel, F0 = mix(f0_dielectric, baseColor,
/// metallic), over a Lambertian lobe of colour baseColor·(1 − metallic)
/// weighted by what the specular lobe does not reflect. KHR_materials_specular
/// scales the dielectric's F0 by specularColor and both its F0 and F90 by
/// specularFactor (the extension's appendix form).
///
/// The diffuse weight: appendix B's (1 − F(v·h)) gains energy at grazing
/// angles (a white smooth dielectric reflects up to 1.7× what it receives at
/// cos θo = 0.05: the specular lobe returns F(θo), the diffuse keeps nearly
/// all the rest). Tessera weights the diffuse lobe by what the specular lobe
/// does not reflect, in the reciprocal form (1 − E(μo))(1 − E(μi)) /
/// (1 − E_avg) with E the dielectric specular albedo (bsdf_albedo.h): the
/// pair then conserves energy (white in, white out) and never gains any.
///
/// Sampling: visible normals for the specular lobe, cosine for the diffuse,
/// chosen by their estimated albedo at wo; pdf() is the matching mixture.
#include "shading/bsdf_albedo.h"
#include "shading/bsdf_ggx.h"
#include "shading/bsdf_sample.h"
#include "sampling/warp.h"

namespace tessera {

struct PrincipledLobes {
  vec3 diffuse;       ///< baseColor·(1 − metallic)
  vec3 f0;            ///< specular reflectance at normal incidence
  float f0_dielectric;  ///< the non-metal part's F0, ((ior − 1)/(ior + 1))²
  float alpha;        ///< GGX α; below ggx::kSmoothAlpha the lobe is a mirror
  float f90 = 1.0f;   ///< reflectance at grazing: mix(f90_dielectric, 1, metallic)
  float f90_dielectric = 1.0f;  ///< the non-metal part's F90 (KHR_materials_specular's specularFactor)

  [[nodiscard]] bool smooth() const { return alpha < ggx::kSmoothAlpha; }
  [[nodiscard]] bool has_diffuse() const { return diffuse.x > 0.0f || diffuse.y > 0.0f || diffuse.z > 0.0f; }

  /// (1 − E(μo))(1 − E(μi)) / (1 − E_avg) for the dielectric F0.
  [[nodiscard]] float diffuse_weight(float cos_o, float cos_i) const {
    const SpecularAlbedo& t = SpecularAlbedo::get();
    const float a = smooth() ? 0.0f : alpha;
    const float denom = 1.0f - t.E_avg(a, f0_dielectric, f90_dielectric);
    if (!(denom > 1e-4f)) return 0.0f;
    return (1.0f - t.E(cos_o, a, f0_dielectric, f90_dielectric)) * (1.0f - t.E(cos_i, a, f0_dielectric, f90_dielectric)) /
           denom;
  }

  /// Probability of sampling the specular lobe from wo: its Fresnel at wo
  /// against the diffuse albedo, kept away from 0 and 1 when both lobes exist
  /// so neither is starved.
  [[nodiscard]] float specular_probability(float cos_o) const {
    if (!has_diffuse()) return 1.0f;
    const float s = luminance(ggx::schlick(f0, f90, cos_o));
    const float dw = luminance(diffuse) * (1.0f - SpecularAlbedo::get().E(cos_o, alpha, f0_dielectric, f90_dielectric));
    const float p = s / std::max(s + dw, 1e-20f);
    return glm::clamp(p, 0.1f, 0.9f);
  }

  /// f(wo, wi) without the cosine; the smooth lobe's delta is not included.
  [[nodiscard]] vec3 eval(const vec3& wo, const vec3& wi) const {
    if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return vec3(0.0f);
    vec3 f = diffuse * (kInvPi * diffuse_weight(wo.z, wi.z));
    if (!smooth()) {
      const vec3 h = glm::normalize(wo + wi);
      const ggx::Distribution d{alpha};
      f += ggx::schlick(f0, f90, glm::dot(wo, h)) * (d.D(h) * d.G2(wo, wi) / (4.0f * wo.z * wi.z));
    }
    return f;
  }

  [[nodiscard]] float pdf(const vec3& wo, const vec3& wi) const {
    if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return 0.0f;
    const float ps = specular_probability(wo.z);
    float p = (1.0f - ps) * wi.z * kInvPi;
    if (!smooth()) {
      const vec3 h = glm::normalize(wo + wi);
      const float c = glm::dot(wo, h);
      if (c > 0.0f) p += ps * ggx::Distribution{alpha}.visible_pdf(wo, h) / (4.0f * c);
    }
    return p;
  }

  [[nodiscard]] bool sample(const vec3& wo, float u_lobe, vec2 u, BsdfSample& s) const {
    if (!(wo.z > 0.0f)) return false;
    const float ps = specular_probability(wo.z);
    s.transmit = false;
    if (u_lobe < ps) {
      if (smooth()) {
        s.wi = vec3(-wo.x, -wo.y, wo.z);
        s.delta = true;
        s.pdf = ps;
        s.weight = ggx::schlick(f0, f90, wo.z) / ps;
        return true;
      }
      const vec3 h = ggx::Distribution{alpha}.sample_visible(wo, u);
      s.wi = ggx::reflect(wo, h);
    } else {
      s.wi = sample_cosine_hemisphere(u);
    }
    if (!(s.wi.z > 0.0f)) return false;
    s.delta = false;
    s.pdf = pdf(wo, s.wi);
    if (!(s.pdf > 0.0f)) return false;
    s.weight = eval(wo, s.wi) * (s.wi.z / s.pdf);
    return true;
  }
};

}  // namespace tessera
