#pragma once
/// What a scene can need from the renderer, as a set of feature bits. The
/// integrator is compiled for a few such sets (render/render_variants.h); a
/// scene's own set (render/scene_features.cpp) picks the cheapest variant
/// that covers it, and the stats name each bit used or left out.
#include <cstdint>

namespace tessera {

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
inline constexpr FeatureSet kEnvironment = 1u << 9;     ///< a light at infinity: escaped rays, NEE with MIS
inline constexpr FeatureSet kLayers = 1u << 10;         ///< KHR_materials_clearcoat / _sheen layers over the base
inline constexpr FeatureSet kCompiledBits = (1u << 11) - 1;
// Reported only: handled at run time by the accel and the per-instance identity flag.
inline constexpr FeatureSet kInstancing = 1u << 11;  ///< some instance has a transform
inline constexpr FeatureSet kTlas = 1u << 12;        ///< a TLAS over many objects
inline constexpr FeatureSet kAll = kCompiledBits;
inline constexpr int kCount = 13;
}  // namespace feat

/// Human-readable name of one feature bit.
[[nodiscard]] const char* feature_name(FeatureSet bit);

}  // namespace tessera
