#include "scheduler/render_session.h"

#include "scheduler/tile_order.h"
#include "shading/bsdf_albedo.h"
#include "shading/bsdf_sheen.h"

#include <algorithm>
#include <atomic>

namespace tessera {
namespace {

/// Builds the process-wide tables the scene's shading needs, so that the
/// first sample of the timed render does not, and returns the build time.
double finish_build(const PathIntegrator& integrator, std::chrono::steady_clock::time_point start) {
  const FeatureSet used = integrator.features().used;
  if (used & (feat::kSpecular | feat::kTransmission | feat::kLayers)) (void)SpecularAlbedo::get();
  if (used & feat::kLayers) (void)SheenAlbedo::get();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

RenderSession::RenderSession(ArenaPool& pool, const Scene& scene, const RenderConfig& cfg,
                             std::shared_ptr<const EnvironmentLight> image_environment,
                             std::shared_ptr<const PreparedScene> prepared)
    : pool_(pool),
      cfg_(cfg),
      build_start_(std::chrono::steady_clock::now()),
      reused_(prepared != nullptr),
      prepared_(prepared ? std::move(prepared) : std::make_shared<const PreparedScene>(scene, cfg.tlas, cfg.accel)),
      environment_(make_environment(cfg.environment, std::move(image_environment),
                                    !prepared_->lights.empty() || !scene.punctual_lights.empty(), environment_warnings_)),
      integrator_(scene, prepared_->accel, prepared_->lights, cfg, environment_.get(), cfg.environment.visible),
      build_seconds_(finish_build(integrator_, build_start_)),
      tiles_(make_tiles(cfg.width, cfg.height, cfg.tile_size, cfg.tile_order)),
      film_(cfg.width, cfg.height, cfg.aovs),
      threads_(cfg.resolved_threads()) {}

ScheduleResult RenderSession::run_pass(const std::function<void(const Tile&, TraceCounters&)>& render,
                                       const ProgressFn& progress, const CancelToken* cancel,
                                       const TileDoneFn& tile_done, const TileGate& closed) {
  std::atomic<size_t> cut{0};
  TileScheduler sched(pool_);
  ScheduleResult sr = sched.run(
      tiles_.size(), threads_,
      [&](size_t i, TraceCounters& c) {
        if (closed && closed()) {
          cut.fetch_add(1, std::memory_order_relaxed);
          return;
        }
        render(tiles_[i], c);
        if (tile_done) tile_done(tiles_[i], film_);
      },
      progress, cancel);
  sr.tiles_cut = cut.load();
  return sr;
}

ScheduleResult RenderSession::add_samples(uint64_t count, const ProgressFn& progress, const CancelToken* cancel,
                                          const TileDoneFn& tile_done, const TileGate& closed) {
  const std::vector<uint32_t>& taken = film_.samples_taken();
  const bool even = std::all_of(taken.begin(), taken.end(), [&](uint32_t n) { return n == done_; });
  ScheduleResult sr;
  if (even) {
    const uint64_t first = done_;
    sr = run_pass([&](const Tile& t, TraceCounters& c) { integrator_.render_tile(t, film_, c, first, count); },
                  progress, cancel, tile_done, closed);
  } else {
    // After a pass cut short or spread unevenly the pixels do not all hold
    // done_: each goes on from its own next sample.
    const std::vector<uint32_t> counts(film_.samples_taken().size(), uint32_t(count));
    sr = run_pass([&](const Tile& t, TraceCounters& c) { integrator_.render_tile(t, film_, c, counts.data()); },
                  progress, cancel, tile_done, closed);
  }
  done_ += count;
  return sr;
}

ScheduleResult RenderSession::add_samples(const std::vector<uint32_t>& counts, const ProgressFn& progress,
                                          const CancelToken* cancel, const TileDoneFn& tile_done,
                                          const TileGate& closed) {
  if (cfg_.adaptive.enabled()) film_.keep_spp_channel(true);
  return run_pass([&](const Tile& t, TraceCounters& c) { integrator_.render_tile(t, film_, c, counts.data()); },
                  progress, cancel, tile_done, closed);
}

}  // namespace tessera
