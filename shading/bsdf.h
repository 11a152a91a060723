#pragma once
/// The BSDF at one shading point: a plain struct chosen by a switch on its
/// kind, no virtual call. Lambert is the exact diffuse of the default scenes;
/// Principled is glTF metallic-roughness (bsdf_principled.h), optionally
/// mixed with a dielectric (bsdf_dielectric.h) by KHR_materials_transmission:
///   f = (1 − w)·principled + w·dielectric,  w = (1 − metallic)·transmission,
/// where the principled part's metallic is rescaled to metallic / (1 − w) so
/// the mixture keeps glTF's weights: the metal share stays `metallic`, the
/// diffuse share (1 − metallic)(1 − transmission). Layered puts clearcoat
/// and sheen (bsdf_layers.h) over that base.
///
/// Everything is in the local shading frame (z = shading normal on wo's
/// side): wo.z > 0, wi.z < 0 means transmission.
#include "shading/bsdf_dielectric.h"
#include "shading/bsdf_lambert.h"
#include "shading/bsdf_layers.h"
#include "shading/bsdf_principled.h"

namespace tessera {

struct Bsdf {
  enum class Kind : uint8_t { Lambert, Principled, Layered };
  Kind kind = Kind::Lambert;
  vec3 albedo{0.0f};   ///< Lambert
  PrincipledLobes pr{};  ///< Principled, and the base of Layered
  float mix_t = 0.0f;  ///< weight of the dielectric part (0: none)
  DielectricLobe di{};
  LayerLobes layers{};  ///< Layered

  /// Whether sample() reads its lobe-selection number (Lambert does not, so
  /// a diffuse-only scene draws exactly the sample dimensions it always did).
  [[nodiscard]] bool needs_lobe_choice() const { return kind != Kind::Lambert; }

  [[nodiscard]] vec3 eval(const vec3& wo, const vec3& wi) const {
    if (kind == Kind::Lambert) return lambert::eval(albedo, wo, wi);
    const vec3 f = base_eval(wo, wi);
    if (kind != Kind::Layered) return f;
    const LayerLobes::Weights w = layers.weights(wo.z);
    return f * w.base_scale + layers.eval_layers(w, wo, wi);
  }

  [[nodiscard]] float pdf(const vec3& wo, const vec3& wi) const {
    if (kind == Kind::Lambert) return lambert::pdf(wo, wi);
    if (kind != Kind::Layered) return base_pdf(wo, wi);
    if (!(wo.z > 0.0f)) return 0.0f;
    const LayerLobes::Weights w = layers.weights(wo.z);
    return w.coat * layers.coat_pdf(wo, wi) + w.sheen * sheen::pdf(wi) + w.base_scale * base_pdf(wo, wi);
  }

  [[nodiscard]] bool sample(const vec3& wo, float u_lobe, vec2 u, BsdfSample& s) const {
    if (kind == Kind::Lambert) return lambert::sample(albedo, u, s);
    if (kind != Kind::Layered) return base_sample(wo, u_lobe, u, s);
    if (!(wo.z > 0.0f)) return false;
    // Coat, sheen or base, each with the share of the light it returns at wo.
    const LayerLobes::Weights w = layers.weights(wo.z);
    if (u_lobe < w.coat) {
      bool delta = false;
      if (!layers.sample_coat(wo, u, s.wi, delta)) return false;
      s.transmit = false;
      if (delta) {  // the mirror coat returns w.coat along wi, chosen with probability w.coat
        s.delta = true;
        s.pdf = w.coat;
        s.weight = vec3(1.0f);
        return true;
      }
    } else if (u_lobe < w.coat + w.sheen) {
      s.wi = sheen::sample(u);
      s.transmit = false;
    } else {
      if (!(w.base_scale > 0.0f)) return false;
      const float u_rest = std::min((u_lobe - w.coat - w.sheen) / w.base_scale, kOneMinusEpsilon);
      if (!base_sample(wo, u_rest, u, s)) return false;
      if (s.delta) {  // base_scale weighs the lobe and its choice alike: the weight stands
        s.pdf *= w.base_scale;
        return true;
      }
    }
    s.delta = false;
    s.pdf = pdf(wo, s.wi);
    if (!(s.pdf > 0.0f)) return false;
    s.weight = eval(wo, s.wi) * (std::abs(s.wi.z) / s.pdf);
    return true;
  }

 private:
  // The principled base, mixed with the dielectric by mix_t.
  [[nodiscard]] vec3 base_eval(const vec3& wo, const vec3& wi) const {
    vec3 f(0.0f);
    if (mix_t < 1.0f && wi.z > 0.0f) f = (1.0f - mix_t) * pr.eval(wo, wi);
    if (mix_t > 0.0f) f += mix_t * di.eval(wo, wi);
    return f;
  }

  [[nodiscard]] float base_pdf(const vec3& wo, const vec3& wi) const {
    float p = 0.0f;
    if (mix_t < 1.0f && wi.z > 0.0f) p = (1.0f - mix_t) * pr.pdf(wo, wi);
    if (mix_t > 0.0f) p += mix_t * di.pdf(wo, wi);
    return p;
  }

  [[nodiscard]] bool base_sample(const vec3& wo, float u_lobe, vec2 u, BsdfSample& s) const {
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
    s.pdf = base_pdf(wo, s.wi);
    if (!(s.pdf > 0.0f)) return false;
    s.weight = base_eval(wo, s.wi) * (std::abs(s.wi.z) / s.pdf);
    return true;
  }
};

}  // namespace tessera
