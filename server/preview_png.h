#pragma once
/// A PNG for people and browsers: the linear render through io's display
/// transform (exposure, tone curve, sRGB), 8 bits per channel, encoded in
/// memory — the same encoder as `tessera render -o OUT.png`.
#include "core/image.h"
#include "io/tonemap.h"

#include <cstdint>
#include <vector>

namespace tessera::server {

/// The default transform (exposure 0, clamp) is the plain preview.
[[nodiscard]] std::vector<uint8_t> encode_preview_png(const RgbImage& linear, const DisplayTransform& display = {});

}  // namespace tessera::server
