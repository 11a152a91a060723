#pragma once
/// The scene's ray-query structure: one BLAS per mesh, and over the
/// instances either a linear list (few objects) or a TLAS (a BVH over the
/// instances' world boxes), in one of three layouts (config `accel`): the
/// binary BVH, or the 4- or 8-wide SoA BVH over triangle packets. The
/// TLAS choice is the config's `tlas`; "auto" asks a cost model measured on
/// this project's machines. What was chosen and why is in info().
#include "accel/accel_info.h"
#include "accel/instance_accel.h"
#include "scene/scene.h"
#include "accel/surface_hit.h"
#include "accel/trace_counters.h"

#include <memory>

namespace tessera {

/// Per-ray costs of the two top levels, in ns, measured with
/// `tessera bench tlas-model` (see accel.cpp for the figures and machine).
struct TlasCostModel {
  double list_box_ns;   ///< one instance box of the linear list
  double tlas_ray_ns;   ///< fixed cost of a ray entering the TLAS
  double tlas_node_ns;  ///< one TLAS node visit
};
[[nodiscard]] TlasCostModel tlas_cost_model(AccelType type);

/// The model's verdict for `n` instances and a TLAS whose expected node
/// visits per ray are `node_visits`; fills the estimates and reason of `info`.
bool tlas_cost_model_prefers_tlas(AccelType type, size_t n, double node_visits, AccelInfo& info);

class Accel {
 public:
  Accel(const Scene& scene, TlasMode mode, AccelType type = kDefaultAccel);
  ~Accel();
  Accel(Accel&&) noexcept;
  Accel& operator=(Accel&&) noexcept;

  /// Closest hit; on success `ray.tmax` is the hit distance. `at` is the
  /// alpha-test policy (accel/hit_filters.h's NoAlphaTest, or its
  /// AlphaTest for scenes with alphaMode MASK).
  template <typename AlphaTest = NoAlphaTest>
  bool intersect(Ray& ray, SurfaceHit& hit, TraceCounters& c, const AlphaTest& at = {}) const {
    switch (info_.accel) {
      case AccelType::Bvh8: return bvh8_->intersect(ray, hit, c, at);
      case AccelType::Bvh4: return bvh4_->intersect(ray, hit, c, at);
      case AccelType::Bvh2: break;
    }
    return bvh2_->intersect(ray, hit, c, at);
  }

  /// Any hit with t in (0, ray.tmax).
  template <typename AlphaTest = NoAlphaTest>
  bool occluded(const Ray& ray, TraceCounters& c, const AlphaTest& at = {}) const {
    switch (info_.accel) {
      case AccelType::Bvh8: return bvh8_->occluded(ray, c, at);
      case AccelType::Bvh4: return bvh4_->occluded(ray, c, at);
      case AccelType::Bvh2: break;
    }
    return bvh2_->occluded(ray, c, at);
  }

  [[nodiscard]] const AccelInfo& info() const { return info_; }

 private:
  AccelInfo info_;
  std::unique_ptr<Bvh2Accel> bvh2_;
  std::unique_ptr<WideAccel<4>> bvh4_;
  std::unique_ptr<WideAccel<8>> bvh8_;
};

}  // namespace tessera
