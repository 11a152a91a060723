#pragma once
/// A PNG for people and browsers: the linear render clamped to [0, 1],
/// through the sRGB transfer function, 8 bits per channel, encoded in
/// memory by OpenImageIO.
#include "core/image.h"

#include <cstdint>
#include <vector>

namespace tessera::server {

[[nodiscard]] std::vector<uint8_t> encode_preview_png(const RgbImage& linear);

/// The sRGB OETF of a linear value clamped to [0, 1], as an 8-bit code.
[[nodiscard]] uint8_t srgb8(float linear);

}  // namespace tessera::server
