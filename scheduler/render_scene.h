#pragma once
/// One render from a loaded scene and a validated config: builds the accel
/// and the light table, runs the tiles on the scheduler, returns the film and
/// the stats. The CLI and the server both call this, so the same request
/// gives the same image through either. A config with time_limit_s or
/// target_relmse renders progressively (progressive_plan.h); otherwise one
/// pass of spp X×Y samples.
#include "scheduler/arena_pool.h"
#include "core/image.h"
#include "render/film.h"
#include "render/render_config.h"
#include "scheduler/render_stats.h"
#include "scene/scene.h"
#include "scheduler/tile_scheduler.h"

namespace tessera {

struct RenderCallbacks {
  ProgressFn progress;
  const CancelToken* cancel = nullptr;
  /// Compare against this image (same size, else InputError): every pass
  /// and the final stats then carry the true relMSE, the stats the MSE.
  /// FLIP is the caller's (flip_metric.h): it runs an outside tool.
  const RgbImage* reference = nullptr;
};

struct RenderResult {
  Film film;
  RenderStats stats;
  std::vector<TileRecord> tile_records;
};

[[nodiscard]] RenderResult render_scene(ArenaPool& pool, const Scene& scene, const RenderConfig& cfg,
                                        const RenderCallbacks& cb = {});

}  // namespace tessera
