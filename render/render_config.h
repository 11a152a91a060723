#pragma once
/// The render configuration: every key optional; the defaults are the
/// profiling setup (500×500, 3×3 spp, depth 10, one thread). Parsing
/// validates each key and throws InputError naming the key, the value and
/// what is allowed.
#include "accel/accel_info.h"
#include "render/adaptive_spec.h"
#include "core/input_error.h"
#include "core/named_values.h"
#include "render/aov.h"
#include "render/camera_choice.h"
#include "render/environment_choice.h"
#include "render/render_variants.h"
#include "sampling/sampler.h"

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tessera {

/// The tile orders, the one list of them: X(enumerator, "name"), in the
/// order messages list them. TileOrder, kTileOrders, tile_order_name() and
/// parse_tile_order() come from it; scheduler/tile_order.cpp cuts the tiles
/// for each.
#define TESSERA_TILE_ORDER_TABLE(X) \
  X(RowMajor, "row-major")          \
  X(Morton, "morton")               \
  X(Spiral, "spiral")

#define TESSERA_TILE_ORDER_ENUMERATOR_(order, name) order,
enum class TileOrder { TESSERA_TILE_ORDER_TABLE(TESSERA_TILE_ORDER_ENUMERATOR_) };
#undef TESSERA_TILE_ORDER_ENUMERATOR_

#define TESSERA_TILE_ORDER_NAMED_(order, name) {TileOrder::order, name},
inline constexpr NamedValue<TileOrder> kTileOrders[] = {TESSERA_TILE_ORDER_TABLE(TESSERA_TILE_ORDER_NAMED_)};
#undef TESSERA_TILE_ORDER_NAMED_

[[nodiscard]] constexpr std::string_view tile_order_name(TileOrder o) { return name_of(kTileOrders, o); }
[[nodiscard]] constexpr std::optional<TileOrder> parse_tile_order(std::string_view name) {
  return value_named(kTileOrders, name);
}

/// The render configuration's keys are one table (render_config.cpp): how
/// each parses and validates into the struct, and how it is written back.
/// set(), from_json(), to_json() and the allowed-keys message all come from it.
struct RenderConfig {
  int width = 500;
  int height = 500;
  std::array<int, 2> spp{3, 3};            ///< jittered strata per pixel: X × Y samples
  std::array<int, 2> light_samples{1, 1};  ///< stratified light samples per shading point
  int max_depth = 10;                      ///< scattering events (pbrt's convention)
  bool nee_at_max_depth = true;
  TlasMode tlas = TlasMode::Auto;   ///< "auto": the measured cost model picks (accel.cpp)
  AccelType accel = kDefaultAccel;  ///< ray-query layout: "bvh2", "bvh4", "bvh8"
  int threads = 1;  ///< 0 = all cores
  SamplerType sampler = SamplerType::HaltonOwen;
  uint64_t seed = 0;
  int tile_size = 32;
  TileOrder tile_order = TileOrder::RowMajor;
  int rr_depth = 0;  ///< Russian roulette from this depth on; 0 = off
  float clamp = 0.0f;  ///< max sample luminance-scaled value; 0 = off
  int scene_index = -1;
  bool half_float = false;  ///< EXR channels as half instead of float
  // Progressive rendering (off while both rules are 0 and adaptive is off):
  // passes (scheduler/progressive_plan.h) until a rule is met or max_spp is reached.
  double time_limit_s = 0.0;   ///< render seconds the passes are sized to fill; 0 = off
  double target_relmse = 0.0;  ///< stop once the relMSE (true with a reference, else estimated) is at most this; 0 = off
  uint64_t max_spp = 0;        ///< cap on samples per pixel in progressive mode; 0 = 2^24
  /// Per-pixel stopping (render/adaptive_spec.h); off by default.
  AdaptiveSpec adaptive;
  std::string reference;       ///< reference image, a file name inside the scene's folder; "" = none
  /// Key "variant" (and its old name "render_path", still accepted): "auto",
  /// the cheapest compiled variant covering the scene's features; or a
  /// variant's name from render_variants.h ("full" = every feature).
  std::string variant = "auto";
  /// Which camera renders (render/camera_choice.h); "auto" frames a scene without one.
  CameraSpec camera;
  /// What escaped rays see (render/environment_choice.h); "auto" lights a scene without lights.
  EnvironmentSpec environment;
  /// Extra EXR channels (render/aov.h); none by default.
  AovSet aovs = 0;

  [[nodiscard]] int samples_per_pixel() const { return spp[0] * spp[1]; }
  [[nodiscard]] bool progressive() const { return time_limit_s > 0.0 || target_relmse > 0.0 || adaptive.enabled(); }
  [[nodiscard]] int light_samples_per_point() const { return light_samples[0] * light_samples[1]; }
  /// The effective thread count (threads = 0 resolved to the machine's cores).
  [[nodiscard]] int resolved_threads() const;

  /// Parses and validates a JSON object; keys absent keep their defaults.
  static RenderConfig from_json(const nlohmann::json& j, const RenderConfig& base);
  static RenderConfig from_json(const nlohmann::json& j) { return from_json(j, RenderConfig()); }
  /// Applies one `key=JSON` override, as the CLI's --set does. A failed
  /// set leaves the config as it was; the error names `key` as given.
  void set(const std::string& key, const nlohmann::json& value);
  /// Every key but the old names of keys, each once.
  [[nodiscard]] nlohmann::json to_json() const;
  /// Every key set() accepts, in the table's order, old names included.
  [[nodiscard]] static std::vector<std::string_view> keys();
};

[[nodiscard]] std::string_view tlas_mode_name(TlasMode m);

}  // namespace tessera
