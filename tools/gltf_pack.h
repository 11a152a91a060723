#pragma once
/// A .gltf file as one self-contained document, for a server that reads no
/// file of an inline scene: every buffer and image it names by a relative
/// path is read and put in as a data: URI. The document is sent away, so a
/// URI that leaves the file's folder (absolute, "..", a link out of it,
/// another scheme) is refused rather than read: a downloaded scene cannot
/// make the client upload other files.
#include <nlohmann/json.hpp>

#include <filesystem>

namespace tessera::cli {

/// InputError naming the file (and the URI's field) when it cannot be packed.
[[nodiscard]] nlohmann::json pack_gltf(const std::filesystem::path& file);

}  // namespace tessera::cli
