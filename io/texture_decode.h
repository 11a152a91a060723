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

/// What an image's header says, read without decoding a pixel.
struct ImageHeader {
  int width = 0, height = 0;
  int channels = 0;  ///< as stored (1–4 are read; more are dropped)
  /// The texture's RGBA8 pixels, what the scene keeps.
  [[nodiscard]] uint64_t rgba_bytes() const { return uint64_t(width) * uint64_t(height) * 4; }
  /// The most decode_image holds at once: the RGBA8 result and the 8-bit
  /// pixels as read before they are expanded to RGBA.
  [[nodiscard]] uint64_t decode_bytes() const {
    return rgba_bytes() + uint64_t(width) * uint64_t(height) * uint64_t(channels < 4 ? channels : 4);
  }
};

/// Reads `bytes`' header into `out` and checks it against `limits`; returns
/// an empty string on success, otherwise why the image is unusable.
[[nodiscard]] std::string read_image_header(std::span<const uint8_t> bytes, const ImageLimits& limits, ImageHeader& out);

/// Decodes `bytes` into `out` (name kept for messages). Returns an empty
/// string on success, otherwise why it failed. Notes (e.g. 16-bit channels
/// quantised) are appended to `note`.
[[nodiscard]] std::string decode_image(std::span<const uint8_t> bytes, const ImageLimits& limits, TextureImage& out,
                                       std::string& note);

}  // namespace tessera
