#pragma once
/// Converts a parsed tinygltf model into a Scene, validating every index,
/// accessor and transform it uses; only what the chosen scene references is
/// converted.
#include "io/gltf_loader.h"

#include <functional>
#include <vector>

namespace tinygltf {
class Model;
}

namespace tessera {

/// Reads an image file named by a URI for the converter; returns "" on
/// success, else why not. The loader supplies one bound to its sandbox.
using ImageFileReader = std::function<std::string(const std::string& uri, std::vector<uint8_t>& out)>;

[[nodiscard]] Scene gltf_to_scene(const tinygltf::Model& model, const std::string& name, const LoadOptions& opt,
                                  const ImageFileReader& read_image = {});

/// gltf_to_scene's checks and budget without decoding an image (headers are
/// read for their size); the geometry is converted and dropped.
[[nodiscard]] SceneCost check_gltf_model(const tinygltf::Model& model, const std::string& name, const LoadOptions& opt,
                                         const ImageFileReader& read_image = {});

}  // namespace tessera
