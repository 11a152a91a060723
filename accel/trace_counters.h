#pragma once
/// Per-thread event counters of the hot loop. Each render thread owns one and
/// they are summed once per tile, so no shared atomic is touched per ray.
#include <cstdint>

namespace tessera {

struct TraceCounters {
  uint64_t camera_rays = 0;
  uint64_t bounce_rays = 0;
  uint64_t shadow_rays = 0;
  uint64_t box_tests = 0;       ///< ray–box slab tests (BLAS and TLAS nodes, instance boxes)
  uint64_t triangle_tests = 0;  ///< ray–triangle tests, hit or not (a wide leaf counts every packet lane)
  uint64_t hits = 0;            ///< queries that found geometry (closest hits and occluded shadow rays)
  uint64_t nonfinite_samples = 0;

  [[nodiscard]] uint64_t rays() const { return camera_rays + bounce_rays + shadow_rays; }
  TraceCounters& operator+=(const TraceCounters& o) {
    camera_rays += o.camera_rays;
    bounce_rays += o.bounce_rays;
    shadow_rays += o.shadow_rays;
    box_tests += o.box_tests;
    triangle_tests += o.triangle_tests;
    hits += o.hits;
    nonfinite_samples += o.nonfinite_samples;
    return *this;
  }
};

}  // namespace tessera
