#pragma once
/// Arbitrary output variables: what the camera ray's first hit was, written
/// as extra EXR channels beside the beauty image for denoisers (Intel Open
/// Image Denoise takes albedo and normal) and compositing. The one list of
/// them; the config key `aovs` names any subset. Averaged over the pixel's
/// samples: albedo over all of them (a miss counts black), the others over
/// the samples whose camera ray hit something (a pixel no ray hit holds 0).
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace tessera {

enum class Aov : uint8_t { Albedo, Normal, Depth, Position };

struct AovInfo {
  Aov aov;
  std::string_view name;  ///< as the config names it
  int channels;
  std::array<std::string_view, 3> channel_names;  ///< as the EXR spells them
  std::string_view meaning;
};

inline constexpr AovInfo kAovs[] = {
    {Aov::Albedo, "albedo", 3, {"albedo.R", "albedo.G", "albedo.B"},
     "reflectance at the first hit: the diffuse colour plus the specular F0, 1 for glass"},
    {Aov::Normal, "normal", 3, {"N.X", "N.Y", "N.Z"}, "world-space shading normal at the first hit, facing the camera"},
    {Aov::Depth, "depth", 1, {"Z", "", ""}, "distance from the camera along the ray to the first hit"},
    {Aov::Position, "position", 3, {"P.X", "P.Y", "P.Z"}, "world-space position of the first hit"},
};

/// A set of AOVs, one bit per kAovs entry.
using AovSet = uint32_t;
[[nodiscard]] constexpr AovSet aov_bit(Aov a) { return AovSet(1) << unsigned(a); }

[[nodiscard]] constexpr std::optional<Aov> parse_aov(std::string_view name) {
  for (const AovInfo& i : kAovs)
    if (i.name == name) return i.aov;
  return std::nullopt;
}

/// Channels of the set, in kAovs order.
[[nodiscard]] constexpr int aov_channels(AovSet set) {
  int n = 0;
  for (const AovInfo& i : kAovs)
    if (set & aov_bit(i.aov)) n += i.channels;
  return n;
}

}  // namespace tessera
