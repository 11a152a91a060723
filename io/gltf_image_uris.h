#pragma once
/// The external image URIs a glTF document names, found by a light SAX scan
/// of its JSON before tinygltf parses it, so the loader can keep tinygltf
/// from reading those files: the converter reads (through the same sandbox)
/// and decodes only the images the rendered scene uses.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace tessera::gltf {

/// images[*].uri values that are not data: URIs, as written (still
/// percent-encoded). `bytes` is glTF JSON or a GLB; anything unparsable
/// yields an empty list (tinygltf then reports the error itself).
[[nodiscard]] std::vector<std::string> external_image_uris(std::span<const uint8_t> bytes);

/// Percent-decoding exactly as tinygltf applies it to URIs ('+' is a space).
[[nodiscard]] std::string uri_decode(const std::string& uri);

}  // namespace tessera::gltf
