#pragma once
/// The layers glTF puts over its metallic-roughness base, in the Khronos BRDF
/// appendix's forms:
///   sheen (KHR_materials_sheen):  sheened = sheen + base · (1 − max(sheenColor) · E_sheen(μo))
///   clearcoat (KHR_materials_clearcoat):
///     f = c · Fc(μo) · f_coat + (1 − c · Fc(μo)) · sheened,
///     Fc = Schlick with F0 = 0.04 (ior 1.5) at the view angle, f_coat a GGX
///     lobe of α = clearcoatRoughness² without Fresnel (a mirror below
///     ggx::kSmoothAlpha).
/// Sampling picks coat, sheen or base in proportion to the energy each
/// returns at wo (c·Fc, then the sheen's albedo, then the rest); pdf() is the
/// matching mixture, so MIS sees one consistent BSDF.
#include "shading/bsdf_ggx.h"
#include "shading/bsdf_sample.h"
#include "shading/bsdf_sheen.h"

namespace tessera {

struct LayerLobes {
  float coat = 0.0f;        ///< clearcoatFactor
  float coat_alpha = 0.0f;  ///< GGX α of the coat
  vec3 sheen_color{0.0f};
  float sheen_roughness = 0.0f;

  static constexpr float kCoatF0 = 0.04f;

  /// What each layer takes of the light leaving along wo (μo = wo.z > 0).
  struct Weights {
    float coat;        ///< c · Fc(μo): the coat's own share
    float through;     ///< 1 − c · Fc(μo): what passes the coat
    float sheen;       ///< through · max(sheenColor) · E_sheen(μo)
    float base_scale;  ///< through · (1 − max(sheenColor) · E_sheen(μo)): the base's factor
  };
  [[nodiscard]] Weights weights(float mu_o) const {
    Weights w;
    w.coat = coat > 0.0f ? coat * ggx::schlick(kCoatF0, mu_o) : 0.0f;
    w.through = 1.0f - w.coat;
    const float s = max_component(sheen_color);
    const float es = s > 0.0f ? s * SheenAlbedo::get().E(mu_o, sheen_roughness) : 0.0f;
    w.sheen = w.through * es;
    w.base_scale = w.through * (1.0f - es);
    return w;
  }
  [[nodiscard]] bool coat_smooth() const { return coat_alpha < ggx::kSmoothAlpha; }

  /// The coat's and the sheen's f (no delta), weighted.
  [[nodiscard]] vec3 eval_layers(const Weights& w, const vec3& wo, const vec3& wi) const {
    if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return vec3(0.0f);
    vec3 f(0.0f);
    if (w.sheen > 0.0f)
      f += w.through * sheen_color * sheen::eval(sheen::alpha_from_roughness(sheen_roughness), wo, wi);
    if (w.coat > 0.0f && !coat_smooth()) {
      const vec3 h = glm::normalize(wo + wi);
      const ggx::Distribution d{coat_alpha};
      f += vec3(w.coat * d.D(h) * d.G2(wo, wi) / (4.0f * wo.z * wi.z));
    }
    return f;
  }

  /// Densities of the coat's and the sheen's own sampling of wi.
  [[nodiscard]] float coat_pdf(const vec3& wo, const vec3& wi) const {
    if (coat_smooth() || !(wo.z > 0.0f) || !(wi.z > 0.0f)) return 0.0f;
    const vec3 h = glm::normalize(wo + wi);
    const float c = glm::dot(wo, h);
    return c > 0.0f ? ggx::Distribution{coat_alpha}.visible_pdf(wo, h) / (4.0f * c) : 0.0f;
  }

  /// Samples the coat (true: wi set; `delta` for a mirror coat).
  [[nodiscard]] bool sample_coat(const vec3& wo, vec2 u, vec3& wi, bool& delta) const {
    delta = coat_smooth();
    wi = delta ? vec3(-wo.x, -wo.y, wo.z) : ggx::reflect(wo, ggx::Distribution{coat_alpha}.sample_visible(wo, u));
    return wi.z > 0.0f;
  }
};

}  // namespace tessera
