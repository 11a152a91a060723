#pragma once
/// One render from a loaded scene and a validated config: builds the accel
/// and the light table, runs the tiles on the scheduler, returns the film and
/// the stats. The CLI and the server both call this, so the same request
/// gives the same image through either.
#include "arena_pool.h"
#include "film.h"
#include "render_config.h"
#include "render_stats.h"
#include "scene.h"
#include "tile_scheduler.h"

namespace tessera {

struct RenderCallbacks {
  ProgressFn progress;
  const CancelToken* cancel = nullptr;
};

struct RenderResult {
  Film film;
  RenderStats stats;
  std::vector<TileRecord> tile_records;
};

[[nodiscard]] RenderResult render_scene(ArenaPool& pool, const Scene& scene, const RenderConfig& cfg,
                                        const RenderCallbacks& cb = {});

}  // namespace tessera
