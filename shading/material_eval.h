#pragma once
/// A material evaluated at a shading point: base colour (factor × vertex
/// colour × texture), emission (factor × texture), and the BSDF, reading
/// only what the render path's feature set compiles in.
#include "shading/bsdf.h"
#include "scene/feature_set.h"
#include "scene/scene.h"
#include "shading/shading_point.h"
#include "scene/texture.h"

namespace tessera {

template <FeatureSet F>
[[nodiscard]] inline vec4 lookup(const Scene& scene, const TextureSlot& slot, const ShadingPoint& sp) {
  return sample_texture(scene.textures[size_t(slot.image)], slot, slot.transform(sp.uv[slot.texcoord]));
}

/// Linear RGBA base colour.
template <FeatureSet F>
[[nodiscard]] inline vec4 eval_base_color(const Scene& scene, const Material& mat, const ShadingPoint& sp) {
  vec4 c(mat.base_color, mat.alpha);
  if constexpr ((F & feat::kVertexColors) != 0) c *= sp.color;
  if constexpr ((F & feat::kTextures) != 0) {
    if (mat.base_color_tex.used()) c *= lookup<F>(scene, mat.base_color_tex, sp);
  }
  (void)scene;
  (void)sp;
  return c;
}

template <FeatureSet F>
[[nodiscard]] inline vec3 eval_emission(const Scene& scene, const Material& mat, const ShadingPoint& sp) {
  vec3 e = mat.emission;
  if constexpr ((F & feat::kTextures) != 0) {
    if (mat.emissive_tex.used()) e *= vec3(lookup<F>(scene, mat.emissive_tex, sp));
  }
  (void)scene;
  (void)sp;
  return e;
}

template <FeatureSet F>
[[nodiscard]] inline Bsdf make_bsdf(const Scene& scene, const Material& mat, const ShadingPoint& sp) {
  const vec3 base = vec3(eval_base_color<F>(scene, mat, sp));
  Bsdf bsdf;
  if constexpr ((F & feat::kSpecular) == 0) {
    bsdf.kind = Bsdf::Kind::Lambert;
    bsdf.albedo = base;
    return bsdf;
  } else {
    if (mat.lambert) {
      bsdf.kind = Bsdf::Kind::Lambert;
      bsdf.albedo = base;
      return bsdf;
    }
    float metallic = mat.metallic, roughness = mat.roughness;
    if constexpr ((F & feat::kTextures) != 0) {
      if (mat.metallic_roughness_tex.used()) {
        const vec4 t = lookup<F>(scene, mat.metallic_roughness_tex, sp);
        roughness *= t.y;  // glTF: green = roughness, blue = metalness
        metallic *= t.z;
      }
    }
    metallic = glm::clamp(metallic, 0.0f, 1.0f);
    const float alpha = ggx::alpha_from_roughness(roughness);
    bsdf.kind = Bsdf::Kind::Principled;
    if constexpr ((F & feat::kTransmission) != 0) {
      bsdf.mix_t = (1.0f - metallic) * glm::clamp(mat.transmission, 0.0f, 1.0f);
      if (bsdf.mix_t > 0.0f) {
        bsdf.di.alpha = alpha;
        bsdf.di.thin = mat.thin_walled;
        bsdf.di.eta = (mat.thin_walled || sp.front) ? mat.ior : 1.0f / mat.ior;
        bsdf.di.tint = base;
      }
    }
    const float m = bsdf.mix_t < 1.0f ? metallic / (1.0f - bsdf.mix_t) : 0.0f;
    const float r = (mat.ior - 1.0f) / (mat.ior + 1.0f);
    // KHR_materials_specular: F0 = min(F0(ior) · specularColor, 1) · specularFactor, F90 = specularFactor.
    const vec3 f0_dielectric = glm::min(vec3(r * r) * mat.specular_color, vec3(1.0f)) * mat.specular;
    bsdf.pr.f0_dielectric = max_component(f0_dielectric);  // the diffuse weight keeps the strongest channel's share
    bsdf.pr.f90_dielectric = mat.specular;
    bsdf.pr.f0 = glm::mix(f0_dielectric, base, m);
    bsdf.pr.f90 = 1.0f - (1.0f - mat.specular) * (1.0f - m);  // mix(specular, 1, m), exactly 1 when specular is
    bsdf.pr.diffuse = base * (1.0f - m);
    bsdf.pr.alpha = alpha;
    if constexpr ((F & feat::kLayers) != 0) {
      if (mat.layered()) {
        bsdf.kind = Bsdf::Kind::Layered;
        bsdf.layers.coat = glm::clamp(mat.clearcoat, 0.0f, 1.0f);
        bsdf.layers.coat_alpha = ggx::alpha_from_roughness(mat.clearcoat_roughness);
        bsdf.layers.sheen_color = mat.sheen_color;
        bsdf.layers.sheen_roughness = mat.sheen_roughness;
      }
    }
    return bsdf;
  }
}

}  // namespace tessera
