#pragma once
/// Converts a parsed tinygltf model into a Scene, validating every index,
/// accessor and transform it uses; only what the chosen scene references is
/// converted.
#include "gltf_loader.h"

namespace tinygltf {
class Model;
}

namespace tessera {

[[nodiscard]] Scene gltf_to_scene(const tinygltf::Model& model, const std::string& name, const LoadOptions& opt);

}  // namespace tessera
