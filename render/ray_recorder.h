#pragma once
/// What the path tracer traces, captured for the traversal benchmark: the
/// integrator is a template on its recorder, and the renderer's recorder
/// (NoRayRecorder) is empty, so recording costs the normal path nothing.
#include "core/ray.h"

#include <vector>

namespace tessera {

struct RecordedRay {
  vec3 origin;
  vec3 direction;
  float tmax;
};

struct NoRayRecorder {
  static constexpr bool kRecords = false;
  void on_camera(const Ray&) {}
  void on_bounce(const Ray&) {}
  void on_shadow(const Ray&) {}
};

/// Keeps every ray of the kinds asked for.
struct RayRecorder {
  static constexpr bool kRecords = true;
  bool camera = true, bounce = true, shadow = true;
  std::vector<RecordedRay> camera_rays, bounce_rays, shadow_rays;

  void on_camera(const Ray& r) {
    if (camera) camera_rays.push_back({r.origin(), r.direction(), r.tmax});
  }
  void on_bounce(const Ray& r) {
    if (bounce) bounce_rays.push_back({r.origin(), r.direction(), r.tmax});
  }
  void on_shadow(const Ray& r) {
    if (shadow) shadow_rays.push_back({r.origin(), r.direction(), r.tmax});
  }
};

}  // namespace tessera
