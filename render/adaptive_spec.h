#pragma once
/// Adaptive sampling's settings (config key "adaptive"): after `min_spp`
/// samples, a pixel whose relative standard error (pixel_error.h) and its
/// 3×3 neighbours' are all at most `threshold` takes no more; the others
/// go on in passes until `max_spp`. Off while threshold is 0.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace tessera {

struct AdaptiveSpec {
  double threshold = 0.0;  ///< relative standard error of a pixel's mean at which it stops; 0 = off
  uint64_t min_spp = 16;   ///< every pixel takes at least this many (its variance estimate needs a few)
  uint64_t max_spp = 1024;

  [[nodiscard]] bool enabled() const { return threshold > 0.0; }
  bool operator==(const AdaptiveSpec&) const = default;
};

/// Parses null or false (off) or {"threshold": t, "min_spp": m, "max_spp": M}
/// (threshold required, the others optional; 2 <= m <= M <= 2^24). Throws
/// InputError naming `field` or the offending member ("config.adaptive.min_spp").
[[nodiscard]] AdaptiveSpec parse_adaptive_spec(const nlohmann::json& j, const std::string& field);
/// The form parse_adaptive_spec() reads back: null when off.
[[nodiscard]] nlohmann::json adaptive_spec_to_json(const AdaptiveSpec& a);

}  // namespace tessera
