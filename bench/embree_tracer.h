#pragma once
/// Embree 3 on the benchmark's rays (bench only, when libembree-dev is
/// installed: the product never needs it). The same scene is given to Embree
/// either flattened (every instance's triangles in world space, one BVH: how
/// one would use Embree for a small static scene) or instanced (one scene per
/// mesh under instance geometries, like Tessera's two levels).
#include "render/ray_recorder.h"
#include "scene/scene.h"

#include <memory>
#include <string>

namespace tessera::bench {

class EmbreeTracer {
 public:
  enum class Layout { Flat, Instanced };
  EmbreeTracer(const Scene& scene, Layout layout);
  ~EmbreeTracer();
  EmbreeTracer(const EmbreeTracer&) = delete;
  EmbreeTracer& operator=(const EmbreeTracer&) = delete;

  /// rtcIntersect1: closest hit in (0, tmax]; its distance in `t`.
  bool intersect(const RecordedRay& r, float& t) const;
  /// rtcOccluded1.
  bool occluded(const RecordedRay& r) const;

  [[nodiscard]] double build_seconds() const { return build_seconds_; }
  [[nodiscard]] Layout layout() const { return layout_; }
  [[nodiscard]] static std::string version();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Layout layout_;
  double build_seconds_ = 0.0;
};

}  // namespace tessera::bench
