#pragma once
/// From linear render values to 8-bit display codes: an exposure in stops,
/// a tone curve, the sRGB transfer function. PNG and JPEG output (files and
/// the server's image/png) all go through display_rgb8, so they agree.
#include "core/image.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tessera {

enum class Tonemap {
  Clamp,  ///< clamp to [0, 1]: exact below 1, highlights clip
  Aces,   ///< Stephen Hill's fit of the ACES RRT + sRGB ODT: a filmic shoulder
};

struct TonemapInfo {
  Tonemap tonemap;
  std::string_view name;
  std::string_view summary;
};

/// The one table of tone curves: parsing, names and help all read it.
inline constexpr TonemapInfo kTonemaps[] = {
    {Tonemap::Clamp, "clamp", "clamp to [0, 1], then sRGB (the default)"},
    {Tonemap::Aces, "aces", "ACES filmic curve (Hill's RRT+ODT fit), then sRGB"},
};

/// Accepts exactly the names in kTonemaps (case-sensitive, like the other config names).
[[nodiscard]] constexpr std::optional<Tonemap> parse_tonemap(std::string_view name) {
  for (const TonemapInfo& t : kTonemaps)
    if (t.name == name) return t.tonemap;
  return std::nullopt;
}

[[nodiscard]] constexpr std::string_view tonemap_name(Tonemap tonemap) {
  for (const TonemapInfo& t : kTonemaps)
    if (t.tonemap == tonemap) return t.name;
  return "unknown";
}

/// parse_tonemap, or InputError naming `field` and listing the names.
[[nodiscard]] Tonemap tonemap_from_name(std::string_view name, const std::string& field);

/// The accepted names for an error message, quoted as the config errors quote
/// them: "\"clamp\" or \"aces\"".
[[nodiscard]] std::string tonemap_choices();

/// Exposure in stops (linear values are multiplied by 2^exposure): finite and
/// within [-kMaxExposure, kMaxExposure], else InputError naming `field`.
inline constexpr double kMaxExposure = 64.0;
void check_exposure(double stops, const std::string& field);

struct DisplayTransform {
  double exposure = 0.0;  ///< stops
  Tonemap tonemap = Tonemap::Clamp;
};

/// The sRGB OETF (IEC 61966-2-1) of a value in [0, 1].
[[nodiscard]] float srgb_oetf(float linear01);
/// The ACESFitted curve on one linear sRGB colour, in place; the result is
/// display-linear in [0, 1] (apply srgb_oetf for the code values).
void aces_fitted(float rgb[3]);
/// One pixel through the transform: three display-linear values in [0, 1]
/// (NaN and negatives become 0, +inf becomes the curve's white).
void tonemap_pixel(const float in[3], const DisplayTransform& t, float out[3]);
/// The whole image as 8-bit sRGB codes, interleaved RGB:
/// round(255 * srgb_oetf(tonemap(2^exposure * x))).
[[nodiscard]] std::vector<uint8_t> display_rgb8(const RgbImage& linear, const DisplayTransform& t);

}  // namespace tessera
