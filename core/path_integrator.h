#pragma once
/// Unidirectional path tracing with next-event estimation on emissive
/// triangles and MIS (power heuristic) between BSDF and light sampling.
/// Knows nothing of threads: it fills the film pixels of one tile and counts.
#include "accel.h"
#include "area_lights.h"
#include "film.h"
#include "render_config.h"
#include "scene.h"
#include "tile.h"
#include "trace_counters.h"

#include <functional>

namespace tessera {

class PathIntegrator {
 public:
  PathIntegrator(const Scene& scene, const Accel& accel, const AreaLights& lights, const RenderConfig& cfg);
  PathIntegrator(const PathIntegrator&) = delete;  // tile_fn_ points at this object
  PathIntegrator& operator=(const PathIntegrator&) = delete;

  /// Renders samples [first_sample, first_sample + count) of every pixel in
  /// `tile`, adding them to the film. Each sample is a pure function of
  /// (seed, pixel, sample index), so tiles may run on any thread in any order.
  /// Sample s lies in pixel stratum s mod (X·Y) of the spp grid, so every run
  /// of X·Y consecutive indices starting at a multiple of X·Y (a "round")
  /// covers each stratum once. Sums are accumulated in index order: rendering
  /// [0, a) then [a, N) gives the same bits as [0, N) at once.
  void render_tile(const Tile& tile, Film& film, TraceCounters& counters, uint64_t first_sample, uint64_t count) const;
  void render_tile(const Tile& tile, Film& film, TraceCounters& counters) const {
    render_tile(tile, film, counters, 0, uint64_t(cfg_.samples_per_pixel()));
  }

  template <typename Sampler>
  [[nodiscard]] vec3 radiance(Ray ray, Sampler& sampler, TraceCounters& c) const;

 private:
  template <typename Sampler>
  void render_tile_with(Sampler sampler, const Tile& tile, Film& film, TraceCounters& c, uint64_t first,
                        uint64_t count) const;

  const Scene& scene_;
  const Accel& accel_;
  const AreaLights& lights_;
  RenderConfig cfg_;
  float aspect_;
  /// render_tile_with() bound to a sampler built once here: building one
  /// (Owen prefix tables, ~5 ms) per tile cost more than a small tile's
  /// samples, and a progressive render pays it every pass. Each tile copies
  /// the prototype (its tables are shared, read-only).
  std::function<void(const Tile&, Film&, TraceCounters&, uint64_t, uint64_t)> tile_fn_;
};

}  // namespace tessera
