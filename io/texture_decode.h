#pragma once
/// Decoding one PNG or JPEG held in memory (OpenImageIO through an
/// IOMemReader: no temporary file, no path) into 8-bit RGBA, with limits on
/// its size checked from the header before any pixel is decoded.
#include "scene/texture.h"

#include <cstdint>
#include <span>
#include <string>

namespace tessera {

struct ImageLimits {
  int max_dimension = 16384;
  uint64_t max_pixels = uint64_t(1) << 26;  ///< 64 Mpixel = 256 MiB of RGBA8
};

/// Decodes `bytes` into `out` (name kept for messages). Returns an empty
/// string on success, otherwise why it failed. Notes (e.g. 16-bit channels
/// quantised) are appended to `note`.
[[nodiscard]] std::string decode_image(std::span<const uint8_t> bytes, const ImageLimits& limits, TextureImage& out,
                                       std::string& note);

}  // namespace tessera
