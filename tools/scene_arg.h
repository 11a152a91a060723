#pragma once
/// The SCENE argument of `tessera submit` as the API's scene object:
///   NAME        {"name": NAME}: a scene of the server's --scenes folder
///   FILE.glb    {"glb_base64": …}: the file's bytes
///   FILE.gltf   {"gltf": {…}}: the document, its files packed in (gltf_pack.h)
/// A path is told from a name by its extension, so a name never reads a
/// local file by accident.
#include <nlohmann/json.hpp>

#include <string>

namespace tessera::cli {

/// UsageError for an argument that is neither; InputError for a file that
/// cannot be read or packed.
[[nodiscard]] nlohmann::json scene_object(const std::string& arg);

/// "…/x.json": a batch body rather than a scene.
[[nodiscard]] bool is_batch_file(const std::string& arg);

}  // namespace tessera::cli
