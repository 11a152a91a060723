#include "renderer.h"

#include "accel.h"
#include "area_lights.h"
#include "path_integrator.h"
#include "tile_order.h"

#include <chrono>

namespace tessera {

RenderResult render_scene(ArenaPool& pool, const Scene& scene, const RenderConfig& cfg, const RenderCallbacks& cb) {
  using Clock = std::chrono::steady_clock;
  RenderResult out;
  RenderStats& st = out.stats;
  const auto tb = Clock::now();
  const Accel accel(scene, cfg.tlas, cfg.accel);
  const AreaLights lights(scene);
  st.build_seconds = std::chrono::duration<double>(Clock::now() - tb).count();
  st.accel = accel.info();
  st.lights = lights.size();
  st.instances = scene.instances.size();
  for (const Mesh& m : scene.meshes) st.triangles += m.triangle_count();
  st.instanced_triangles = scene.instanced_triangle_count();
  st.warnings = scene.warnings;
  if (!st.accel.tlas_used) st.features_left_out.push_back("tlas: " + st.accel.tlas_reason);
  if (lights.empty()) st.features_left_out.push_back("next-event estimation: the scene has no emissive triangles");
  if (cfg.clamp > 0.0f) st.warnings.push_back("clamp " + std::to_string(cfg.clamp) + " is on: sample values are clamped (biased)");

  out.film = Film(cfg.width, cfg.height);
  const std::vector<Tile> tiles = make_tiles(cfg.width, cfg.height, cfg.tile_size, cfg.tile_order);
  const PathIntegrator integrator(scene, accel, lights, cfg);
  TileScheduler sched(pool);
  const int threads = cfg.resolved_threads();
  ScheduleResult sr = sched.run(
      tiles.size(), threads,
      [&](size_t i, TraceCounters& c) { integrator.render_tile(tiles[i], out.film, c); }, cb.progress, cb.cancel);

  st.render_seconds = sr.seconds;
  st.counters = sr.counters;
  st.threads = threads;
  st.threads_used = sr.threads_used;
  st.tiles = tiles.size();
  st.samples_per_pixel = uint64_t(cfg.samples_per_pixel());
  st.cancelled = sr.cancelled;
  st.thread_busy_seconds = std::move(sr.thread_busy_seconds);
  st.thread_tiles = std::move(sr.thread_tiles);
  out.tile_records = std::move(sr.tiles);
  return out;
}

}  // namespace tessera
