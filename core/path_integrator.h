#pragma once
/// Unidirectional path tracing with next-event estimation on emissive
/// triangles and MIS (power heuristic) between BSDF and light sampling.
/// Knows nothing of threads: it fills the film pixels of one tile and counts.
#include "accel.h"
#include "area_lights.h"
#include "film.h"
#include "ray_recorder.h"
#include "render_config.h"
#include "scene.h"
#include "tile.h"
#include "trace_counters.h"

namespace tessera {

class PathIntegrator {
 public:
  PathIntegrator(const Scene& scene, const Accel& accel, const AreaLights& lights, const RenderConfig& cfg);

  /// Renders samples [first_sample, first_sample + count) of every pixel in
  /// `tile`, adding them to the film. Each sample is a pure function of
  /// (seed, pixel, sample index), so tiles may run on any thread in any order.
  void render_tile(const Tile& tile, Film& film, TraceCounters& counters, uint64_t first_sample, uint64_t count) const;
  void render_tile(const Tile& tile, Film& film, TraceCounters& counters) const {
    render_tile(tile, film, counters, 0, uint64_t(cfg_.samples_per_pixel()));
  }

  /// Traces the same paths as render_tile but writes no film: every ray goes
  /// to `rec` (for the traversal benchmark).
  void record_tile(const Tile& tile, RayRecorder& rec, TraceCounters& counters, uint64_t first_sample,
                   uint64_t count) const;

  template <typename Sampler, typename Recorder = NoRayRecorder>
  [[nodiscard]] vec3 radiance(Ray ray, Sampler& sampler, TraceCounters& c, Recorder& rec) const;
  template <typename Sampler>
  [[nodiscard]] vec3 radiance(Ray ray, Sampler& sampler, TraceCounters& c) const {
    NoRayRecorder none;
    return radiance(ray, sampler, c, none);
  }

 private:
  template <typename Sampler, typename Recorder>
  void render_tile_with(Sampler sampler, const Tile& tile, Film* film, TraceCounters& c, uint64_t first,
                        uint64_t count, Recorder& rec) const;

  const Scene& scene_;
  const Accel& accel_;
  const AreaLights& lights_;
  RenderConfig cfg_;
  float aspect_;
};

}  // namespace tessera
