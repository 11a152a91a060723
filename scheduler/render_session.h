#pragma once
/// A render in progress: the accel, light table and integrator built once,
/// the film, and how many samples per pixel it holds. add_samples() renders
/// the next `count` sample indices of every pixel on the tile scheduler: the
/// whole of a plain render, or one pass of a progressive one.
#include "accel/accel.h"
#include "lights/area_lights.h"
#include "scheduler/arena_pool.h"
#include "scheduler/prepared_scene.h"
#include "render/film.h"
#include "render/path_integrator.h"
#include "render/render_config.h"
#include "scene/scene.h"
#include "scheduler/tile_scheduler.h"

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace tessera {

class RenderSession {
 public:
  /// `image_environment`: the light of an image environment
  /// (config.environment; image_environment()), else null.
  /// `prepared`: the accel and light table built for this scene and cfg's
  /// accel and tlas before (PreparedSceneCache), else null: built here.
  RenderSession(ArenaPool& pool, const Scene& scene, const RenderConfig& cfg,
                std::shared_ptr<const EnvironmentLight> image_environment = nullptr,
                std::shared_ptr<const PreparedScene> prepared = nullptr);
  RenderSession(const RenderSession&) = delete;  // one render: its film is never copied
  RenderSession& operator=(const RenderSession&) = delete;

  /// Called on the worker thread that rendered a tile, right after: the
  /// film's pixels inside it hold this pass's samples (other tiles may be
  /// being written meanwhile).
  using TileDoneFn = std::function<void(const Tile& tile, const Film& film)>;

  /// Asked before each tile: true once no more tiles may start (a time
  /// limit has passed); the tiles not started keep the samples they had.
  using TileGate = std::function<bool()>;

  /// Renders samples [samples_per_pixel(), samples_per_pixel() + count) of
  /// every pixel. A cancelled pass leaves some tiles without its samples.
  ScheduleResult add_samples(uint64_t count, const ProgressFn& progress = {}, const CancelToken* cancel = nullptr,
                             const TileDoneFn& tile_done = {}, const TileGate& closed = {});
  /// Renders counts[i] more samples of pixel i (row-major), each from its
  /// own next sample index: a pass of adaptive sampling.
  ScheduleResult add_samples(const std::vector<uint32_t>& counts, const ProgressFn& progress = {},
                             const CancelToken* cancel = nullptr, const TileDoneFn& tile_done = {},
                             const TileGate& closed = {});

  [[nodiscard]] const Film& film() const { return film_; }
  [[nodiscard]] Film& film() { return film_; }
  /// Samples per pixel of the uniform passes; with adaptive passes, see film().samples_taken().
  [[nodiscard]] uint64_t samples_per_pixel() const { return done_; }
  [[nodiscard]] const std::vector<Tile>& tiles() const { return tiles_; }
  [[nodiscard]] const Accel& accel() const { return prepared_->accel; }
  [[nodiscard]] const AreaLights& lights() const { return prepared_->lights; }
  /// Whether the accel and light table came prebuilt (not built by this session).
  [[nodiscard]] bool reused_prepared() const { return reused_; }
  [[nodiscard]] const PathIntegrator& integrator() const { return integrator_; }
  /// The environment the config chose for this scene, or null for none.
  [[nodiscard]] const EnvironmentLight* environment() const { return environment_.get(); }
  /// What choosing the environment warned of ("auto" lighting a scene without lights).
  [[nodiscard]] const std::vector<std::string>& environment_warnings() const { return environment_warnings_; }
  [[nodiscard]] double build_seconds() const { return build_seconds_; }
  [[nodiscard]] int threads() const { return threads_; }

 private:
  ArenaPool& pool_;
  RenderConfig cfg_;
  std::chrono::steady_clock::time_point build_start_;  // first: the members below are timed from it
  bool reused_;
  std::shared_ptr<const PreparedScene> prepared_;
  std::vector<std::string> environment_warnings_;
  std::shared_ptr<const EnvironmentLight> environment_;
  PathIntegrator integrator_;  // builds the sampler's tables: part of the build time
  // The shading tables too (render_session.cpp), before build_seconds_ is taken.
  double build_seconds_;
  std::vector<Tile> tiles_;
  Film film_;
  int threads_;
  uint64_t done_ = 0;

  /// Runs render(tile) over the tiles, skipping those `closed` shuts out.
  ScheduleResult run_pass(const std::function<void(const Tile&, TraceCounters&)>& render, const ProgressFn& progress,
                          const CancelToken* cancel, const TileDoneFn& tile_done, const TileGate& closed);
};

}  // namespace tessera
