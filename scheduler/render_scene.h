#pragma once
/// One render from a loaded scene and a validated config: builds the accel
/// and the light table, runs the tiles on the scheduler, returns the film and
/// the stats. The CLI and the server both call this, so the same request
/// gives the same image through either. A config with time_limit_s,
/// target_relmse or adaptive renders progressively (progressive_plan.h);
/// otherwise one pass of spp X×Y samples. With a reference, the comparison (MSE, relMSE,
/// FLIP) is part of the render, so every caller reports the same figures.
#include "scheduler/arena_pool.h"
#include "scheduler/prepared_scene.h"
#include "core/image.h"
#include "render/film.h"
#include "render/render_config.h"
#include "scheduler/render_session.h"
#include "scheduler/render_stats.h"
#include "scene/scene.h"
#include "scheduler/tile_scheduler.h"

#include <functional>

namespace tessera {

struct RenderCallbacks {
  /// Tiles done of the running pass's tiles.
  ProgressFn progress;
  /// The fraction of the whole planned work done (work_progress.h), after
  /// every tile; from worker threads, so it may arrive out of order.
  std::function<void(double fraction)> work_done;
  /// After every tile, on its worker thread (RenderSession::TileDoneFn):
  /// what a live preview copies.
  RenderSession::TileDoneFn tile_done;
  /// After every finished pass, on the calling thread.
  std::function<void(const PassRecord& pass)> pass_done;
  const CancelToken* cancel = nullptr;
  /// Seconds on a steady clock, read for the time limit and the stats'
  /// render_seconds; empty: std::chrono::steady_clock. Tests pass a fake one
  /// so that the time rule is checked without depending on timing.
  std::function<double()> clock;
  /// Compare against this image (same size, else InputError): every pass
  /// and the final stats then carry the true relMSE, the stats the MSE and
  /// `reference_name`.
  const RgbImage* reference = nullptr;
  std::string reference_name;
  /// Also compute FLIP against the reference once the render is done
  /// (flip_metric.h: an outside tool, about a second; skipped when cancelled).
  bool flip = false;
  /// The light of an image environment (config.environment), built from
  /// the map the front end read where its rules allow; required for one.
  /// `environment_reused`: an earlier render built it (stats
  /// environment_cached); otherwise its build time is this render's.
  std::shared_ptr<const PreparedEnvironment> environment;
  bool environment_reused = false;
  /// The scene's accel and light table for this config's accel and tlas
  /// (PreparedSceneCache); null: the render builds its own. `prepared_reused`:
  /// an earlier render built them (stats accel_cached); otherwise they were
  /// built for this render and their build time is its build_seconds.
  std::shared_ptr<const PreparedScene> prepared;
  bool prepared_reused = false;
};

struct RenderResult {
  Film film;
  RenderStats stats;
  std::vector<TileRecord> tile_records;
};

[[nodiscard]] RenderResult render_scene(ArenaPool& pool, const Scene& scene, const RenderConfig& cfg,
                                        const RenderCallbacks& cb = {});

}  // namespace tessera
