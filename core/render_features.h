#pragma once
/// What a scene needs from the renderer, as a set of feature bits, and the
/// render paths compiled for a few such sets. Each loaded scene is compiled
/// into its FeatureSet once per render; the dispatcher runs the cheapest
/// compiled path that covers it, so an untextured scene never interpolates
/// UVs, a diffuse-only scene never evaluates GGX, a scene without punctual
/// lights never branches on light types.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace tessera {

struct Scene;
class Accel;
class LightSampler;

using FeatureSet = uint32_t;

/// Bits the integrator is specialised on (compile-time template parameter).
namespace feat {
inline constexpr FeatureSet kShadingNormals = 1u << 0;  ///< interpolated vertex normals
inline constexpr FeatureSet kVertexColors = 1u << 1;    ///< COLOR_0 multiplies base colour
inline constexpr FeatureSet kTextures = 1u << 2;        ///< UVs and texture lookups
inline constexpr FeatureSet kNormalMaps = 1u << 3;      ///< tangent frames and normalTexture
inline constexpr FeatureSet kAlphaMask = 1u << 4;       ///< any-hit alpha test in traversal
inline constexpr FeatureSet kSpecular = 1u << 5;        ///< GGX metallic-roughness lobes
inline constexpr FeatureSet kTransmission = 1u << 6;    ///< dielectric transmission
inline constexpr FeatureSet kAreaLights = 1u << 7;      ///< NEE on emissive triangles, MIS
inline constexpr FeatureSet kDeltaLights = 1u << 8;     ///< KHR_lights_punctual in NEE
inline constexpr FeatureSet kCompiledBits = (1u << 9) - 1;
// Reported only: handled at run time by the accel and the per-instance identity flag.
inline constexpr FeatureSet kInstancing = 1u << 9;  ///< some instance has a transform
inline constexpr FeatureSet kTlas = 1u << 10;       ///< a TLAS over many objects
inline constexpr FeatureSet kAll = kCompiledBits;
inline constexpr int kCount = 11;
}  // namespace feat

/// The render paths compiled into the integrator, cheapest first. A scene
/// runs on the first one whose set contains all of the scene's bits; the
/// last is the full-featured path (every bit).
struct RenderPath {
  const char* name;
  FeatureSet features;
};
inline constexpr std::array<RenderPath, 10> kRenderPaths = {{
    {"lambert", feat::kAreaLights},
    {"lambert+punctual", feat::kAreaLights | feat::kDeltaLights},
    {"lambert-smooth", feat::kAreaLights | feat::kShadingNormals | feat::kVertexColors},
    {"lambert-smooth+punctual", feat::kAreaLights | feat::kDeltaLights | feat::kShadingNormals | feat::kVertexColors},
    {"pbr", feat::kAreaLights | feat::kShadingNormals | feat::kVertexColors | feat::kSpecular | feat::kTransmission},
    {"pbr+punctual", feat::kAreaLights | feat::kDeltaLights | feat::kShadingNormals | feat::kVertexColors |
                         feat::kSpecular | feat::kTransmission},
    {"pbr-textured", feat::kAreaLights | feat::kShadingNormals | feat::kVertexColors | feat::kSpecular |
                         feat::kTransmission | feat::kTextures | feat::kNormalMaps},
    {"pbr-textured+punctual", feat::kAreaLights | feat::kDeltaLights | feat::kShadingNormals | feat::kVertexColors |
                                  feat::kSpecular | feat::kTransmission | feat::kTextures | feat::kNormalMaps},
    {"pbr-textured-masked", feat::kAll & ~feat::kDeltaLights},
    {"full", feat::kAll},
}};
inline constexpr size_t kFullRenderPath = kRenderPaths.size() - 1;
static_assert(kRenderPaths[kFullRenderPath].features == feat::kAll);

/// Index of the cheapest compiled path covering `needed` (compiled bits only).
[[nodiscard]] constexpr size_t choose_render_path(FeatureSet needed) {
  needed &= feat::kCompiledBits;
  for (size_t i = 0; i < kRenderPaths.size(); ++i)
    if ((kRenderPaths[i].features & needed) == needed) return i;
  return kFullRenderPath;
}

/// Calls fn(std::integral_constant<FeatureSet, kRenderPaths[index].features>).
template <size_t I = 0, typename Fn>
decltype(auto) with_render_path(size_t index, Fn&& fn) {
  if constexpr (I + 1 < kRenderPaths.size()) {
    if (index != I) return with_render_path<I + 1>(index, std::forward<Fn>(fn));
  }
  return std::forward<Fn>(fn)(std::integral_constant<FeatureSet, kRenderPaths[I].features>{});
}

/// The scene compiled into its feature set, with a line per feature for the stats.
struct SceneFeatures {
  FeatureSet used = 0;
  std::vector<std::string> used_names;       ///< "feature: why it is needed"
  std::vector<std::string> left_out_names;   ///< "feature: why it is not"
};

/// What `scene` needs, given the lights and the accel built for it.
[[nodiscard]] SceneFeatures scene_features(const Scene& scene, const LightSampler& lights, const Accel& accel);

/// Human-readable name of one feature bit.
[[nodiscard]] const char* feature_name(FeatureSet bit);

}  // namespace tessera
