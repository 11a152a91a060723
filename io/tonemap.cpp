#include "io/tonemap.h"

#include "core/input_error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

namespace tessera {

std::string tonemap_choices() {
  std::string s;
  const size_t n = std::size(kTonemaps);
  for (size_t i = 0; i < n; ++i) {
    if (i) s += i + 1 == n ? " or " : ", ";
    s += '"';  // appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "\"" + string&&
    s += kTonemaps[i].name;
    s += '"';
  }
  return s;
}

Tonemap tonemap_from_name(std::string_view name, const std::string& field) {
  if (const auto t = parse_tonemap(name)) return *t;
  throw InputError(InputError::Kind::Invalid, field,
                   "expected " + tonemap_choices() + ", got '" + std::string(name) + "'");
}

void check_exposure(double stops, const std::string& field) {
  if (!std::isfinite(stops) || std::fabs(stops) > kMaxExposure) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "expected an exposure in stops within [-%g, %g], got %g", kMaxExposure, kMaxExposure,
                  stops);
    throw InputError(InputError::Kind::Invalid, field, buf);
  }
}

float srgb_oetf(float x) {
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

// Stephen Hill's "ACESFitted" (BakingLab, ACES.hlsl, MIT licence:
// github.com/TheRealMJP/BakingLab): linear sRGB to the ACES working space
// with the RRT's saturation folded in, a rational fit of the ACES 1.0 RRT and
// sRGB ODT, and back to linear sRGB with the ODT's desaturation. Chosen over
// Narkowicz's 2015 one-curve fit because it runs the curve in the ACES space,
// so bright saturated colours roll off towards white as the real transform
// does instead of staying fully saturated, at the cost of two 3x3 products.
void aces_fitted(float c[3]) {
  // sRGB => XYZ => D65_2_D60 => AP1 => RRT_SAT (rows: output channels).
  static constexpr float kIn[3][3] = {
      {0.59719f, 0.35458f, 0.04823f}, {0.07600f, 0.90834f, 0.01566f}, {0.02840f, 0.13383f, 0.83777f}};
  // ODT_SAT => XYZ => D60_2_D65 => sRGB.
  static constexpr float kOut[3][3] = {
      {1.60475f, -0.53108f, -0.07367f}, {-0.10208f, 1.10813f, -0.00605f}, {-0.00327f, -0.07276f, 1.07602f}};
  float v[3];
  for (int i = 0; i < 3; ++i) v[i] = kIn[i][0] * c[0] + kIn[i][1] * c[1] + kIn[i][2] * c[2];
  for (float& x : v) {
    const float a = x * (x + 0.0245786f) - 0.000090537f;
    const float b = x * (0.983729f * x + 0.4329510f) + 0.238081f;
    x = a / b;
  }
  for (int i = 0; i < 3; ++i)
    c[i] = std::clamp(kOut[i][0] * v[0] + kOut[i][1] * v[1] + kOut[i][2] * v[2], 0.0f, 1.0f);
}

namespace {

// The fit is flat (within 1e-6 of its limit) long before this, and x*x stays finite.
constexpr float kAcesInputMax = 1e6f;

void apply(const float in[3], float scale, Tonemap tonemap, float out[3]) {
  for (int i = 0; i < 3; ++i) {
    const float x = in[i] * scale;
    out[i] = x > 0.0f ? x : 0.0f;  // NaN fails the test too
  }
  switch (tonemap) {
    case Tonemap::Clamp:
      for (int i = 0; i < 3; ++i) out[i] = std::min(out[i], 1.0f);
      break;
    case Tonemap::Aces:
      for (int i = 0; i < 3; ++i) out[i] = std::min(out[i], kAcesInputMax);
      aces_fitted(out);
      break;
  }
}

}  // namespace

void tonemap_pixel(const float in[3], const DisplayTransform& t, float out[3]) {
  apply(in, float(std::exp2(t.exposure)), t.tonemap, out);
}

std::vector<uint8_t> display_rgb8(const RgbImage& img, const DisplayTransform& t) {
  const float scale = float(std::exp2(t.exposure));
  std::vector<uint8_t> codes(img.rgb.size());
  for (size_t p = 0; p + 2 < img.rgb.size(); p += 3) {
    float v[3];
    apply(&img.rgb[p], scale, t.tonemap, v);
    for (int i = 0; i < 3; ++i) codes[p + i] = uint8_t(std::lround(srgb_oetf(v[i]) * 255.0f));
  }
  return codes;
}

}  // namespace tessera
