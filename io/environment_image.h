#pragma once
/// Loading an equirectangular (lat-long) environment map into linear float
/// RGB, from a file (any format OpenImageIO reads: .exr, .hdr, ...) or from
/// bytes in memory (a decoded data: URI; EXR or Radiance HDR only, told by
/// their magic bytes, so no other reader sees untrusted bytes). The size is
/// checked from the header before any pixel is decoded, and every texel
/// after: finite, >= 0 and at most `max_value`. Every failure is an
/// InputError naming the caller's field (e.g. "config.environment.image").
///
/// One channel is grey and is replicated to RGB; two channels are refused
/// (grey + alpha is no radiance); past three, the first three are R, G, B
/// (OpenImageIO orders R, G, B, A first). 8- and 16-bit images that declare
/// sRGB are linearised.
#include "core/image.h"

#include <cstdint>
#include <span>
#include <string>

namespace tessera {

struct EnvironmentImageLimits {
  int max_dimension = 65536;
  uint64_t max_pixels = uint64_t(1) << 26;  ///< 64 Mpixel: 768 MiB of float RGB
  float max_value = 1e7f;                   ///< radiance above this is taken for a broken file
};

/// Reads the map at `path`; errors name `field` (NotFound for a missing file,
/// Malformed for one that is not a readable image, Invalid for a bad size,
/// channel count or texel) and call the file `shown` (default: the path; the
/// server shows only the name it was given).
[[nodiscard]] RgbImage read_environment_image(const std::string& path, const std::string& field,
                                              const EnvironmentImageLimits& limits = {}, const std::string& shown = {});

/// Decodes an EXR or Radiance HDR held in memory; errors as above.
[[nodiscard]] RgbImage decode_environment_image(std::span<const uint8_t> bytes, const std::string& field,
                                                const EnvironmentImageLimits& limits = {});

}  // namespace tessera
