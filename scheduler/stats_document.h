#pragma once
/// The stats document a render publishes: the stats plus the effective
/// config. The CLI (--stats, EXR header) and the server (X-Tessera-Stats,
/// job status, EXR header) both build it here, so one request gives the same
/// document either way. `extra`: keys a front end adds (an object, or null
/// for none), such as the per-rank figures of a render across MPI ranks.
#include "io/exr_io.h"
#include "render/film.h"
#include "render/render_config.h"
#include "scheduler/render_stats.h"

#include <nlohmann/json.hpp>

namespace tessera {

[[nodiscard]] inline nlohmann::json stats_document(const RenderStats& st, const RenderConfig& cfg,
                                                   const nlohmann::json& extra = nullptr) {
  nlohmann::json j = st.to_json();
  j["config"] = cfg.to_json();
  if (extra.is_object()) j.update(extra);
  return j;
}

/// The EXR written for a render: the film's means, channels as the config
/// asks, the stats document as header attributes.
[[nodiscard]] inline ExrOptions film_exr_options(const RenderStats& st, const RenderConfig& cfg,
                                                 const nlohmann::json& extra = nullptr) {
  ExrOptions opt;
  opt.half = cfg.half_float;
  opt.attributes = stats_document(st, cfg, extra);
  return opt;
}

}  // namespace tessera
