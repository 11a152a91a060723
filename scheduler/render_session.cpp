#include "scheduler/render_session.h"

#include "scheduler/tile_order.h"
#include "shading/bsdf_albedo.h"

namespace tessera {
namespace {

/// Builds the process-wide tables the scene's shading needs, so that the
/// first sample of the timed render does not, and returns the build time.
double finish_build(const PathIntegrator& integrator, std::chrono::steady_clock::time_point start) {
  if (integrator.features().used & (feat::kSpecular | feat::kTransmission)) (void)SpecularAlbedo::get();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

RenderSession::RenderSession(ArenaPool& pool, const Scene& scene, const RenderConfig& cfg)
    : pool_(pool),
      cfg_(cfg),
      build_start_(std::chrono::steady_clock::now()),
      accel_(scene, cfg.tlas, cfg.accel),
      lights_(scene),
      integrator_(scene, accel_, lights_, cfg),
      build_seconds_(finish_build(integrator_, build_start_)),
      tiles_(make_tiles(cfg.width, cfg.height, cfg.tile_size, cfg.tile_order)),
      film_(cfg.width, cfg.height),
      threads_(cfg.resolved_threads()) {}

ScheduleResult RenderSession::add_samples(uint64_t count, const ProgressFn& progress, const CancelToken* cancel) {
  const uint64_t first = done_;
  TileScheduler sched(pool_);
  ScheduleResult sr = sched.run(
      tiles_.size(), threads_,
      [&](size_t i, TraceCounters& c) { integrator_.render_tile(tiles_[i], film_, c, first, count); }, progress,
      cancel);
  done_ += count;
  return sr;
}

}  // namespace tessera
