#pragma once
/// Decoded texture images and their lookup: 8-bit RGBA texels as the file
/// stored them, converted per lookup to linear float (through an exact sRGB
/// table for colour textures, /255 for data textures), bilinear filtering in
/// linear space, and glTF's wrap modes. One image may serve as both a colour
/// and a data texture: the colour space belongs to the material's slot.
#include "scene/material.h"
#include "core/math.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tessera {

struct TextureImage {
  std::string name;
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  ///< row-major from the top row (glTF's uv (0,0) is the top-left)

  [[nodiscard]] size_t memory_bytes() const { return rgba.size(); }
};

/// sRGB transfer function decoded (IEC 61966-2-1), one entry per 8-bit code.
/// A namespace-scope table (initialised before main), so lookups carry no guard.
[[nodiscard]] inline std::array<float, 256> make_srgb_to_linear_table() {
  std::array<float, 256> t{};
  for (int i = 0; i < 256; ++i) {
    const double c = i / 255.0;
    t[size_t(i)] = float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
  }
  return t;
}
inline const std::array<float, 256> kSrgbToLinear = make_srgb_to_linear_table();

namespace texture_detail {

/// Brings a coordinate into one period of its wrap mode (NaN → 0), so
/// texel indices stay small whatever the UVs.
[[nodiscard]] inline float reduce(float u, TextureWrap w) {
  if (!std::isfinite(u)) return 0.0f;
  switch (w) {
    case TextureWrap::Repeat: return u - std::floor(u);
    case TextureWrap::Mirror: return u - 2.0f * std::floor(0.5f * u);
    case TextureWrap::Clamp: return glm::clamp(u, 0.0f, 1.0f);
  }
  return u;
}

[[nodiscard]] inline int wrap(int i, int n, TextureWrap w) {
  switch (w) {
    case TextureWrap::Repeat:
      i %= n;
      return i < 0 ? i + n : i;
    case TextureWrap::Mirror: {
      const int p = 2 * n;
      i %= p;
      if (i < 0) i += p;
      return i < n ? i : p - 1 - i;
    }
    case TextureWrap::Clamp: return glm::clamp(i, 0, n - 1);
  }
  return 0;
}

[[nodiscard]] inline vec4 texel(const TextureImage& img, int x, int y, bool srgb) {
  const uint8_t* p = &img.rgba[(size_t(y) * size_t(img.width) + size_t(x)) * 4];
  if (srgb) {
    const auto& t = kSrgbToLinear;
    return vec4(t[p[0]], t[p[1]], t[p[2]], float(p[3]) * (1.0f / 255.0f));
  }
  return vec4(p[0], p[1], p[2], p[3]) * (1.0f / 255.0f);
}

}  // namespace texture_detail

/// Linear RGBA at `uv` (the slot's transform already applied by the caller).
[[nodiscard]] inline vec4 sample_texture(const TextureImage& img, const TextureSlot& slot, vec2 uv) {
  using namespace texture_detail;
  const float u = reduce(uv.x, slot.wrap_s) * float(img.width);
  const float v = reduce(uv.y, slot.wrap_t) * float(img.height);
  if (slot.nearest) {
    const int x = wrap(int(std::floor(u)), img.width, slot.wrap_s);
    const int y = wrap(int(std::floor(v)), img.height, slot.wrap_t);
    return texel(img, x, y, slot.srgb);
  }
  // Bilinear between the four texel centres around (u, v).
  const float x = u - 0.5f, y = v - 0.5f;
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  const float tx = x - fx0, ty = y - fy0;
  const int x0 = wrap(int(fx0), img.width, slot.wrap_s), x1 = wrap(int(fx0) + 1, img.width, slot.wrap_s);
  const int y0 = wrap(int(fy0), img.height, slot.wrap_t), y1 = wrap(int(fy0) + 1, img.height, slot.wrap_t);
  const vec4 a = texel(img, x0, y0, slot.srgb), b = texel(img, x1, y0, slot.srgb);
  const vec4 c = texel(img, x0, y1, slot.srgb), d = texel(img, x1, y1, slot.srgb);
  return (1.0f - ty) * ((1.0f - tx) * a + tx * b) + ty * ((1.0f - tx) * c + tx * d);
}

}  // namespace tessera
