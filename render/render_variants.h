#pragma once
/// The variants of the integrator: the path loop compiled for a few feature
/// sets (scene/feature_set.h). Each loaded scene is compiled into its
/// FeatureSet once per render and runs on the cheapest variant that covers
/// it, so an untextured scene never interpolates UVs, a diffuse-only scene
/// never evaluates GGX, a scene without punctual lights never branches on
/// light types.
#include "scene/feature_set.h"

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace tessera {

struct Scene;
class Accel;
class LightSampler;

/// The variants compiled into the integrator, cheapest first. A scene
/// runs on the first one whose set contains all of the scene's bits; the
/// last is the full-featured path (every bit).
struct RenderVariant {
  const char* name;
  FeatureSet features;
};
namespace variant_bits {
inline constexpr FeatureSet kSmooth = feat::kShadingNormals | feat::kVertexColors;
inline constexpr FeatureSet kPbr = kSmooth | feat::kSpecular | feat::kTransmission;
inline constexpr FeatureSet kPbrTextured = kPbr | feat::kTextures | feat::kNormalMaps;
}  // namespace variant_bits

/// Variants with an environment light are what glTF models without lights
/// need; with an environment and punctual lights or alpha masks together,
/// or with clearcoat or sheen, a scene runs on "full".
inline constexpr std::array<RenderVariant, 13> kRenderVariants = {{
    {"lambert", feat::kAreaLights},
    {"lambert+punctual", feat::kAreaLights | feat::kDeltaLights},
    {"lambert+env", feat::kAreaLights | feat::kEnvironment},
    {"lambert-smooth", feat::kAreaLights | variant_bits::kSmooth},
    {"lambert-smooth+punctual", feat::kAreaLights | feat::kDeltaLights | variant_bits::kSmooth},
    {"pbr", feat::kAreaLights | variant_bits::kPbr},
    {"pbr+punctual", feat::kAreaLights | feat::kDeltaLights | variant_bits::kPbr},
    {"pbr+env", feat::kAreaLights | feat::kEnvironment | variant_bits::kPbr},
    {"pbr-textured", feat::kAreaLights | variant_bits::kPbrTextured},
    {"pbr-textured+punctual", feat::kAreaLights | feat::kDeltaLights | variant_bits::kPbrTextured},
    {"pbr-textured+env", feat::kAreaLights | feat::kEnvironment | variant_bits::kPbrTextured},
    {"pbr-textured-masked", feat::kAll & ~(feat::kDeltaLights | feat::kEnvironment | feat::kLayers)},
    {"full", feat::kAll},
}};
inline constexpr size_t kFullVariant = kRenderVariants.size() - 1;
static_assert(kRenderVariants[kFullVariant].features == feat::kAll);

/// Index of the cheapest variant covering `needed` (compiled bits only).
[[nodiscard]] constexpr size_t choose_variant(FeatureSet needed) {
  needed &= feat::kCompiledBits;
  for (size_t i = 0; i < kRenderVariants.size(); ++i)
    if ((kRenderVariants[i].features & needed) == needed) return i;
  return kFullVariant;
}

/// Calls fn(std::integral_constant<FeatureSet, kRenderVariants[index].features>).
template <size_t I = 0, typename Fn>
decltype(auto) with_variant(size_t index, Fn&& fn) {
  if constexpr (I + 1 < kRenderVariants.size()) {
    if (index != I) return with_variant<I + 1>(index, std::forward<Fn>(fn));
  }
  return std::forward<Fn>(fn)(std::integral_constant<FeatureSet, kRenderVariants[I].features>{});
}

/// The scene compiled into its feature set, with a line per feature for the stats.
struct SceneFeatures {
  FeatureSet used = 0;
  std::vector<std::string> used_names;       ///< "feature: why it is needed"
  std::vector<std::string> left_out_names;   ///< "feature: why it is not"
};

/// What `scene` needs, given the lights and the accel built for it.
[[nodiscard]] SceneFeatures scene_features(const Scene& scene, const LightSampler& lights, const Accel& accel);

}  // namespace tessera
