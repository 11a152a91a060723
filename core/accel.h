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

/// The default per-mesh hit test: no mesh is alpha tested (compiled away).
/// An alternative (alpha_test.h) provides active(mesh) and accept(mesh, prim, b1, b2).
struct NoAlphaTest {
  static constexpr bool active(uint32_t) { return false; }
  static constexpr bool accept(uint32_t, uint32_t, float, float) { return true; }
};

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
  template <typename AlphaTest = NoAlphaTest>
  bool intersect(Ray& ray, SurfaceHit& hit, TraceCounters& c, const AlphaTest& at = {}) const {
    bool found = false;
    if (use_tlas_) {
      TraversalCounters tc;
      found = bvh_closest(tlas_, ray.origin(), ray.inv_direction(), 0.0f, ray.tmax, tc,
                          [&](uint32_t first, uint32_t count, float& tmax) {
                            bool any = false;
                            for (uint32_t i = first; i < first + count; ++i)
                              any |= intersect_instance(tlas_.prim_order[i], ray, tmax, hit, c, at);
                            return any;
                          });
      c.box_tests += tc.box_tests;
    } else {
      for (uint32_t i = 0; i < instances_.size(); ++i) {
        float te;
        ++c.box_tests;
        const AABB& b = instances_[i].world_bounds;
        if (!slab_test(b, ray, te)) continue;
        found |= intersect_instance(i, ray, ray.tmax, hit, c, at);
      }
    }
    c.hits += found;
    return found;
  }

  /// Any hit with t in (0, ray.tmax).
  template <typename AlphaTest = NoAlphaTest>
  bool occluded(const Ray& ray, TraceCounters& c, const AlphaTest& at = {}) const {
    bool found = false;
    if (use_tlas_) {
      TraversalCounters tc;
      found = bvh_any(tlas_, ray.origin(), ray.inv_direction(), 0.0f, ray.tmax, tc,
                      [&](uint32_t first, uint32_t count) {
                        for (uint32_t i = first; i < first + count; ++i)
                          if (occluded_instance(tlas_.prim_order[i], ray, c, at)) return true;
                        return false;
                      });
      c.box_tests += tc.box_tests;
    } else {
      for (uint32_t i = 0; i < instances_.size() && !found; ++i) {
        float te;
        ++c.box_tests;
        if (!slab_test(instances_[i].world_bounds, ray, te)) continue;
        found = occluded_instance(i, ray, c, at);
      }
    }
    c.hits += found;
    return found;
  }

  [[nodiscard]] const AccelInfo& info() const { return info_; }

 private:
  template <typename AlphaTest>
  bool intersect_instance(uint32_t i, const Ray& ray, float& tmax, SurfaceHit& hit, TraceCounters& c,
                          const AlphaTest& at) const {
    const Instance& inst = instances_[i];
    const Blas& blas = blas_[inst.mesh];
    const auto run = [&](const vec3& o, const vec3& d, const vec3& inv_d) {
      if (at.active(inst.mesh))
        return blas.intersect(o, d, inv_d, tmax, hit, c, [&](uint32_t prim, const TriangleHit& th) {
          return at.accept(inst.mesh, prim, th.b1, th.b2);
        });
      return blas.intersect(o, d, inv_d, tmax, hit, c);
    };
    bool found;
    if (inst.identity) {
      found = run(ray.origin(), ray.direction(), ray.inv_direction());
    } else {
      // Object-space ray with the same parameter t: the direction is not renormalised.
      const vec3 o = vec3(inst.to_object * vec4(ray.origin(), 1.0f));
      const vec3 d = mat3(inst.to_object) * ray.direction();
      const vec3 inv_d(1.0f / d.x, 1.0f / d.y, 1.0f / d.z);
      found = run(o, d, inv_d);
    }
    if (found) hit.instance = i;
    return found;
  }

  template <typename AlphaTest>
  bool occluded_instance(uint32_t i, const Ray& ray, TraceCounters& c, const AlphaTest& at) const {
    const Instance& inst = instances_[i];
    const Blas& blas = blas_[inst.mesh];
    const auto run = [&](const vec3& o, const vec3& d, const vec3& inv_d) {
      if (at.active(inst.mesh))
        return blas.occluded(o, d, inv_d, ray.tmax, c, [&](uint32_t prim, const TriangleHit& th) {
          return at.accept(inst.mesh, prim, th.b1, th.b2);
        });
      return blas.occluded(o, d, inv_d, ray.tmax, c);
    };
    if (inst.identity) return run(ray.origin(), ray.direction(), ray.inv_direction());
    const vec3 o = vec3(inst.to_object * vec4(ray.origin(), 1.0f));
    const vec3 d = mat3(inst.to_object) * ray.direction();
    const vec3 inv_d(1.0f / d.x, 1.0f / d.y, 1.0f / d.z);
    return run(o, d, inv_d);
  }

  std::vector<Blas> blas_;
  std::vector<Instance> instances_;
  Bvh tlas_;
  bool use_tlas_ = false;
  AccelInfo info_;
};

}  // namespace tessera
