#pragma once
/// The scene's ray-query structure: one BLAS per mesh, and over the
/// instances either a linear list (few objects) or a TLAS (a BVH over the
/// instances' world boxes). The choice is the config's `tlas`, and what was
/// chosen and why is reported in the stats.
#include "blas.h"
#include "bvh.h"
#include "scene.h"
#include "surface_hit.h"
#include "trace_counters.h"

#include <string>
#include <vector>

namespace tessera {

enum class TlasMode { Off, On, Auto };

struct AccelInfo {
  bool tlas_used = false;
  std::string tlas_reason;
  size_t blas_count = 0;
  size_t bvh_nodes = 0;
  size_t memory_bytes = 0;
  double build_seconds = 0.0;
};

class Accel {
 public:
  /// Below this many instances a linear list beats a TLAS: the seed found the
  /// TLAS slower for a handful of objects, where a few box tests cost less
  /// than a traversal.
  static constexpr size_t kAutoTlasMinInstances = 16;

  Accel(const Scene& scene, TlasMode mode);

  /// Closest hit; on success `ray.tmax` is the hit distance.
  bool intersect(Ray& ray, SurfaceHit& hit, TraceCounters& c) const {
    bool found = false;
    if (use_tlas_) {
      TraversalCounters tc;
      found = bvh_closest(tlas_, ray.origin(), ray.inv_direction(), 0.0f, ray.tmax, tc,
                          [&](uint32_t first, uint32_t count, float& tmax) {
                            bool any = false;
                            for (uint32_t i = first; i < first + count; ++i)
                              any |= intersect_instance(tlas_.prim_order[i], ray, tmax, hit, c);
                            return any;
                          });
      c.box_tests += tc.box_tests;
    } else {
      for (uint32_t i = 0; i < instances_.size(); ++i) {
        float te;
        ++c.box_tests;
        const AABB& b = instances_[i].world_bounds;
        if (!slab_test(b, ray, te)) continue;
        found |= intersect_instance(i, ray, ray.tmax, hit, c);
      }
    }
    c.hits += found;
    return found;
  }

  /// Any hit with t in (0, ray.tmax).
  bool occluded(const Ray& ray, TraceCounters& c) const {
    bool found = false;
    if (use_tlas_) {
      TraversalCounters tc;
      found = bvh_any(tlas_, ray.origin(), ray.inv_direction(), 0.0f, ray.tmax, tc,
                      [&](uint32_t first, uint32_t count) {
                        for (uint32_t i = first; i < first + count; ++i)
                          if (occluded_instance(tlas_.prim_order[i], ray, c)) return true;
                        return false;
                      });
      c.box_tests += tc.box_tests;
    } else {
      for (uint32_t i = 0; i < instances_.size() && !found; ++i) {
        float te;
        ++c.box_tests;
        if (!slab_test(instances_[i].world_bounds, ray, te)) continue;
        found = occluded_instance(i, ray, c);
      }
    }
    c.hits += found;
    return found;
  }

  [[nodiscard]] const AccelInfo& info() const { return info_; }

 private:
  bool intersect_instance(uint32_t i, const Ray& ray, float& tmax, SurfaceHit& hit, TraceCounters& c) const {
    const Instance& inst = instances_[i];
    const Blas& blas = blas_[inst.mesh];
    bool found;
    if (inst.identity) {
      found = blas.intersect(ray.origin(), ray.direction(), ray.inv_direction(), tmax, hit, c);
    } else {
      // Object-space ray with the same parameter t: the direction is not renormalised.
      const vec3 o = vec3(inst.to_object * vec4(ray.origin(), 1.0f));
      const vec3 d = mat3(inst.to_object) * ray.direction();
      const vec3 inv_d(1.0f / d.x, 1.0f / d.y, 1.0f / d.z);
      found = blas.intersect(o, d, inv_d, tmax, hit, c);
    }
    if (found) hit.instance = i;
    return found;
  }

  bool occluded_instance(uint32_t i, const Ray& ray, TraceCounters& c) const {
    const Instance& inst = instances_[i];
    const Blas& blas = blas_[inst.mesh];
    if (inst.identity) return blas.occluded(ray.origin(), ray.direction(), ray.inv_direction(), ray.tmax, c);
    const vec3 o = vec3(inst.to_object * vec4(ray.origin(), 1.0f));
    const vec3 d = mat3(inst.to_object) * ray.direction();
    const vec3 inv_d(1.0f / d.x, 1.0f / d.y, 1.0f / d.z);
    return blas.occluded(o, d, inv_d, ray.tmax, c);
  }

  std::vector<Blas> blas_;
  std::vector<Instance> instances_;
  Bvh tlas_;
  bool use_tlas_ = false;
  AccelInfo info_;
};

}  // namespace tessera
