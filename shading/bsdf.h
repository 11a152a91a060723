#pragma once
/// The BSDF at one shading point: a plain struct chosen by a switch on its
/// kind, no virtual call. Lambert is the exact diffuse of the default scenes;
/// Principled is glTF metallic-roughness (bsdf_principled.h), optionally
/// mixed with a dielectric (bsdf_dielectric.h) by KHR_materials_transmission:
///   f = (1 − w)·principled + w·dielectric,  w = (1 − metallic)·transmission,
/// where the principled part's metallic is rescaled to metallic / (1 − w) so
/// the mixture keeps glTF's weights: the metal share stays `metallic`, the
/// diffuse share (1 − metallic)(1 − transmission).
///
/// Everything is in the local shading frame (z = shading normal on wo's
/// side): wo.z > 0, wi.z < 0 means transmission.
#include "shading/bsdf_dielectric.h"
#include "shading/bsdf_lambert.h"
#include "shading/bsdf_principled.h"

namespace tessera {

struct Bsdf {
  enum class Kind : uint8_t { Lambert, Principled };
  Kind kind = Kind::Lambert;
  vec3 albedo{0.0f};   ///< Lambert
  PrincipledLobes pr{};  ///< Principled
  float mix_t = 0.0f;  ///< weight of the dielectric part (0: none)
  DielectricLobe di{};

  /// Whether sample() reads its lobe-selection number (Lambert does not, so
  /// a diffuse-only scene draws exactly the sample dimensions it always did).
  [[nodiscard]] bool needs_lobe_choice() const { return kind != Kind::Lambert; }

  [[nodiscard]] vec3 eval(const vec3& wo, const vec3& wi) const {
    if (kind == Kind::Lambert) return lambert::eval(albedo, wo, wi);
    vec3 f(0.0f);
    if (mix_t < 1.0f && wi.z > 0.0f) f = (1.0f - mix_t) * pr.eval(wo, wi);
    if (mix_t > 0.0f) f += mix_t * di.eval(wo, wi);
    return f;
  }

  [[nodiscard]] float pdf(const vec3& wo, const vec3& wi) const {
    if (kind == Kind::Lambert) return lambert::pdf(wo, wi);
    float p = 0.0f;
    if (mix_t < 1.0f && wi.z > 0.0f) p = (1.0f - mix_t) * pr.pdf(wo, wi);
    if (mix_t > 0.0f) p += mix_t * di.pdf(wo, wi);
    return p;
  }

  [[nodiscard]] bool sample(const vec3& wo, float u_lobe, vec2 u, BsdfSample& s) const {
    if (kind == Kind::Lambert) return lambert::sample(albedo, u, s);
    if (mix_t <= 0.0f) return pr.sample(wo, u_lobe, u, s);
    const bool dielectric = u_lobe < mix_t;
    const float p_part = dielectric ? mix_t : 1.0f - mix_t;
    const float u_rest = dielectric ? u_lobe / mix_t : (u_lobe - mix_t) / (1.0f - mix_t);
    if (!(dielectric ? di.sample(wo, glm::min(u_rest, kOneMinusEpsilon), u, s)
                     : pr.sample(wo, glm::min(u_rest, kOneMinusEpsilon), u, s)))
      return false;
    if (s.delta) {  // the part's weight p_part cancels its selection probability
      s.pdf *= p_part;
      return true;
    }
    // A non-delta direction could also have come from the other part: the
    // mixture's own pdf and value keep the estimator (and MIS) consistent.
    s.pdf = pdf(wo, s.wi);
    if (!(s.pdf > 0.0f)) return false;
    s.weight = eval(wo, s.wi) * (std::abs(s.wi.z) / s.pdf);
    return true;
  }
};

}  // namespace tessera
