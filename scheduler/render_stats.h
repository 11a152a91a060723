#pragma once
/// Everything a render reports besides its image: timings, ray and test
/// counts, what the accel chose and why, warnings.
#include "accel/accel.h"
#include "scheduler/progressive_plan.h"
#include "scheduler/tile_scheduler.h"
#include "accel/trace_counters.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace tessera {

struct RenderStats {
  double load_seconds = 0.0;    ///< scene parse and conversion (set by the caller that loaded it)
  double build_seconds = 0.0;   ///< what this render built: BLAS/TLAS and light table (unless reused), environment, tables
  bool accel_cached = false;    ///< the BLAS/TLAS and light table were reused from an earlier render
  std::optional<bool> environment_cached;  ///< with an image environment: its light was reused from an earlier render
  double render_seconds = 0.0;  ///< the tile loop; progressive: to the last pass's end, the estimates between passes included
  TraceCounters counters;
  AccelInfo accel;
  int threads = 0;
  int threads_used = 0;
  size_t tiles = 0;
  size_t lights = 0;
  uint64_t triangles = 0;            ///< unique, over all meshes
  uint64_t instanced_triangles = 0;  ///< counting each instance
  size_t instances = 0;
  uint64_t samples_per_pixel = 0;  ///< the most any pixel took
  uint64_t spp_min = 0, spp_max = 0;  ///< samples taken per pixel (they differ under adaptive sampling or a cut pass)
  double spp_mean = 0.0;
  double time_limit_s = 0.0;  ///< the config's, for time_limit_used (render_seconds over it)
  size_t tiles_cut = 0;  ///< tiles a time limit kept from starting their last pass
  bool cancelled = false;
  std::vector<std::string> warnings;
  std::vector<std::string> features_used;      ///< what this scene needs, and why
  std::vector<std::string> features_left_out;  ///< what this scene did not need, and why
  std::string variant;                         ///< the compiled variant that ran (render_variants.h)
  size_t punctual_lights = 0;
  size_t textures = 0;        ///< decoded images in the scene's texture cache
  size_t texture_bytes = 0;   ///< their memory
  std::vector<double> thread_busy_seconds;
  std::vector<size_t> thread_tiles;

  // Error against time (README "Error estimates"). ε is relmse_epsilon.
  double relmse_epsilon = 0.0;
  std::optional<double> est_relmse;  ///< from the per-pixel sample variance; empty below 2 spp
  std::optional<double> mse, relmse;  ///< against the reference, when one was given
  std::optional<double> est_relmse_bias;  ///< est_relmse / relmse: how far the estimate is off, with a reference
  std::optional<double> flip;         ///< mean HDR-FLIP against the reference, when computable
  std::string reference;              ///< what the reference was (file name), "" = none
  std::string flip_note;              ///< why flip is missing, or how it was computed
  bool progressive = false;
  StopReason stop_reason = StopReason::Complete;
  std::vector<PassRecord> passes;

  [[nodiscard]] std::optional<double> est_efficiency() const {
    if (!est_relmse || !(*est_relmse > 0.0) || !(render_seconds > 0.0)) return std::nullopt;
    return 1.0 / (*est_relmse * render_seconds);
  }

  [[nodiscard]] double mrays_per_second() const {
    return render_seconds > 0.0 ? double(counters.rays()) / render_seconds * 1e-6 : 0.0;
  }
  [[nodiscard]] nlohmann::json to_json() const;
};

}  // namespace tessera
