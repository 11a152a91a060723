#include "scene/feature_set.h"

namespace tessera {

const char* feature_name(FeatureSet bit) {
  switch (bit) {
    case feat::kShadingNormals: return "vertex normals";
    case feat::kVertexColors: return "vertex colours";
    case feat::kTextures: return "textures";
    case feat::kNormalMaps: return "normal maps";
    case feat::kAlphaMask: return "alpha masking";
    case feat::kSpecular: return "specular lobes";
    case feat::kTransmission: return "transmission";
    case feat::kAreaLights: return "area lights";
    case feat::kDeltaLights: return "punctual lights";
    case feat::kEnvironment: return "environment light";
    case feat::kLayers: return "clearcoat and sheen";
    case feat::kInstancing: return "instance transforms";
    case feat::kTlas: return "tlas";
    default: return "?";
  }
}

}  // namespace tessera
