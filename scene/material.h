#pragma once
/// Surface materials: glTF 2.0 metallic-roughness plus the extensions Tessera
/// honours (emissive_strength, ior, transmission, volume's thickness as the
/// thin/solid switch, specular, clearcoat, sheen — their factors —,
/// texture_transform). Plain data: the BSDF for a hit is
/// built from it in bsdf.h, no virtual call anywhere.
#include "core/math.h"

#include <cstdint>
#include <string>

namespace tessera {

enum class AlphaMode : uint8_t { Opaque, Mask };

enum class TextureWrap : uint8_t { Repeat, Clamp, Mirror };

/// A material's reference to a decoded image: which image, which UV set,
/// how it wraps and filters, its colour space, and KHR_texture_transform.
struct TextureSlot {
  int32_t image = -1;  ///< index into Scene::textures; −1 = no texture
  uint8_t texcoord = 0;
  TextureWrap wrap_s = TextureWrap::Repeat;
  TextureWrap wrap_t = TextureWrap::Repeat;
  bool nearest = false;  ///< magFilter NEAREST; bilinear otherwise
  bool srgb = false;     ///< decode sRGB → linear (baseColor, emissive)
  bool has_transform = false;
  /// uv' = (m[0] m[2] m[4]; m[1] m[3] m[5]) · (u, v, 1): offset · rotation · scale.
  float m[6] = {1, 0, 0, 1, 0, 0};

  [[nodiscard]] bool used() const { return image >= 0; }
  [[nodiscard]] vec2 transform(vec2 uv) const {
    if (!has_transform) return uv;
    return vec2(m[0] * uv.x + m[2] * uv.y + m[4], m[1] * uv.x + m[3] * uv.y + m[5]);
  }
};

struct Material {
  std::string name;
  vec3 base_color{0.8f};  ///< linear RGB (baseColorFactor)
  float alpha = 1.0f;     ///< baseColorFactor's alpha
  vec3 emission{0.0f};    ///< emissiveFactor × KHR_materials_emissive_strength
  float metallic = 0.0f;
  float roughness = 1.0f;  ///< perceptual; GGX α = roughness²
  float ior = 1.5f;        ///< KHR_materials_ior
  float transmission = 0.0f;  ///< KHR_materials_transmission
  bool thin_walled = true;    ///< no KHR_materials_volume thickness: transmission does not refract
  bool double_sided = false;  ///< emits from both faces (shading is two-sided either way)
  AlphaMode alpha_mode = AlphaMode::Opaque;
  float alpha_cutoff = 0.5f;
  float normal_scale = 1.0f;
  float specular = 1.0f;         ///< KHR_materials_specular specularFactor
  vec3 specular_color{1.0f};     ///< KHR_materials_specular specularColorFactor (linear)
  float clearcoat = 0.0f;        ///< KHR_materials_clearcoat clearcoatFactor
  float clearcoat_roughness = 0.0f;
  vec3 sheen_color{0.0f};        ///< KHR_materials_sheen sheenColorFactor (linear)
  float sheen_roughness = 0.0f;
  TextureSlot base_color_tex, metallic_roughness_tex, emissive_tex, normal_tex;
  /// Exactly Lambertian: metallic 0, roughness 1, no metallic-roughness
  /// texture, no ior/transmission (the convention of scenes/README.md; the
  /// reference renders treat such materials as pure diffuse).
  bool lambert = true;

  /// A clearcoat or sheen layer over the base.
  [[nodiscard]] bool layered() const { return clearcoat > 0.0f || max_component(sheen_color) > 0.0f; }
  [[nodiscard]] bool emissive() const { return emission.x > 0.0f || emission.y > 0.0f || emission.z > 0.0f; }
  [[nodiscard]] bool textured() const {
    return base_color_tex.used() || metallic_roughness_tex.used() || emissive_tex.used() || normal_tex.used();
  }
};

}  // namespace tessera
