#pragma once
/// The two-level query shared by every layout: one BLAS per mesh, and over
/// the instances either a linear list or a TLAS, each instance seeing the ray
/// in its object space (same t: the direction is not renormalised). BLAS,
/// TLAS and ISA are template parameters, so the renderer's layouts and the
/// tests' scalar references are the same code.
#include "accel/hit_filters.h"
#include "accel/accel_info.h"
#include "accel/blas.h"
#include "scene/scene.h"
#include "accel/surface_hit.h"
#include "accel/tlas.h"
#include "accel/trace_counters.h"
#include "accel/wide_blas.h"

#include <type_traits>
#include <vector>

namespace tessera {

/// How InstanceAccel queries one BLAS type: the per-ray data it precomputes
/// once per space (world, or an instance's object space) and the calls.
template <class BlasT, class Isa, class Test>
struct BlasQuery;

template <class Isa, class Test>
struct BlasQuery<Blas, Isa, Test> {
  struct RayData {
    vec3 o, d, inv_d;
    RayData(const vec3& o_, const vec3& d_, const vec3& inv_d_) : o(o_), d(d_), inv_d(inv_d_) {}
  };
  template <class HitFilter>
  static bool closest(const Blas& b, const RayData& r, float& tmax, SurfaceHit& hit, TraceCounters& c,
                      const HitFilter& accept) {
    return b.intersect(r.o, r.d, r.inv_d, tmax, hit, c, accept);
  }
  template <class HitFilter>
  static bool any(const Blas& b, const RayData& r, float tmax, TraceCounters& c, const HitFilter& accept) {
    return b.occluded(r.o, r.d, r.inv_d, tmax, c, accept);
  }
};

template <int N, class Isa, class Test>
struct BlasQuery<WideBlas<N>, Isa, Test> {
  using RayData = WideRay<N, Isa, Test>;
  template <class HitFilter>
  static bool closest(const WideBlas<N>& b, const RayData& r, float& tmax, SurfaceHit& hit, TraceCounters& c,
                      const HitFilter& accept) {
    return b.template intersect<Isa, Test>(r, tmax, hit, c, accept);
  }
  template <class HitFilter>
  static bool any(const WideBlas<N>& b, const RayData& r, float tmax, TraceCounters& c, const HitFilter& accept) {
    return b.template occluded<Isa, Test>(r, tmax, c, accept);
  }
};

/// `Test` is the wide BLASes' triangle test (the binary BLAS has its own).
template <class BlasT, class TlasT, class Isa, class Test = WatertightTest>
class InstanceAccel {
  using Query = BlasQuery<BlasT, Isa, Test>;
  using RayData = typename Query::RayData;

 public:
  /// Builds the BLASes and, as `mode` and the cost model decide, the TLAS;
  /// fills the build figures of `info`.
  InstanceAccel(const Scene& scene, TlasMode mode, AccelInfo& info);

  /// Closest hit; on success `ray.tmax` is the hit distance. `at` is the
  /// alpha-test policy (NoAlphaTest: compiled away).
  template <class AlphaTest = NoAlphaTest>
  bool intersect(Ray& ray, SurfaceHit& hit, TraceCounters& c, const AlphaTest& at = {}) const {
    const RayData world(ray.origin(), ray.direction(), ray.inv_direction());
    bool found = false;
    if (use_tlas_) {
      TraversalCounters tc;
      found = tlas_closest(ray, world, tc, [&](uint32_t i, float& tmax) {
        return intersect_instance(i, ray, world, tmax, hit, c, at);
      });
      c.box_tests += tc.box_tests;
    } else {
      for (uint32_t i = 0; i < instances_.size(); ++i) {
        float te;
        ++c.box_tests;
        if (!slab_test(instances_[i].world_bounds, ray, te)) continue;
        found |= intersect_instance(i, ray, world, ray.tmax, hit, c, at);
      }
    }
    c.hits += found;
    return found;
  }

  /// Any hit with t in (0, ray.tmax).
  template <class AlphaTest = NoAlphaTest>
  bool occluded(const Ray& ray, TraceCounters& c, const AlphaTest& at = {}) const {
    const RayData world(ray.origin(), ray.direction(), ray.inv_direction());
    bool found = false;
    if (use_tlas_) {
      TraversalCounters tc;
      found = tlas_any(ray, world, tc, [&](uint32_t i) { return occluded_instance(i, ray, world, c, at); });
      c.box_tests += tc.box_tests;
    } else {
      for (uint32_t i = 0; i < instances_.size() && !found; ++i) {
        float te;
        ++c.box_tests;
        if (!slab_test(instances_[i].world_bounds, ray, te)) continue;
        found = occluded_instance(i, ray, world, c, at);
      }
    }
    c.hits += found;
    return found;
  }

  [[nodiscard]] bool tlas_used() const { return use_tlas_; }

 private:
  static constexpr bool kBinaryBlas = std::is_same_v<BlasT, Blas>;

  template <class Fn>
  bool tlas_closest(Ray& ray, const RayData& world, TraversalCounters& tc, Fn&& fn) const {
    if constexpr (kBinaryBlas) return tlas_.template closest<Isa>(ray, ray.tmax, tc, fn);
    else return tlas_.template closest<Isa>(world.node, ray.tmax, tc, fn);
  }
  template <class Fn>
  bool tlas_any(const Ray& ray, const RayData& world, TraversalCounters& tc, Fn&& fn) const {
    if constexpr (kBinaryBlas) return tlas_.template any<Isa>(ray, ray.tmax, tc, fn);
    else return tlas_.template any<Isa>(world.node, ray.tmax, tc, fn);
  }

  /// The instance's object-space ray (same parameter t: the direction is not
  /// renormalised).
  static RayData object_ray(const Instance& inst, const Ray& ray) {
    const vec3 o = vec3(inst.to_object * vec4(ray.origin(), 1.0f));
    const vec3 d = mat3(inst.to_object) * ray.direction();
    return RayData(o, d, vec3(1.0f / d.x, 1.0f / d.y, 1.0f / d.z));
  }

  /// Calls fn(filter) with the BLAS hit filter of instance `inst`: the alpha
  /// test's accept for a masked mesh, else none (the unfiltered leaf loop).
  template <class AlphaTest, class Fn>
  static bool with_filter(const Instance& inst, const AlphaTest& at, Fn&& fn) {
    if constexpr (!std::is_same_v<AlphaTest, NoAlphaTest>) {
      if (at.active(inst.mesh))
        return fn([&](uint32_t prim, const TriangleHit& th) { return at.accept(inst.mesh, prim, th.b1, th.b2); });
    }
    return fn(AcceptAllHits{});
  }

  template <class AlphaTest>
  bool intersect_instance(uint32_t i, const Ray& ray, const RayData& world, float& tmax, SurfaceHit& hit,
                          TraceCounters& c, const AlphaTest& at) const {
    const Instance& inst = instances_[i];
    const BlasT& blas = blas_[inst.mesh];
    const bool found = with_filter(inst, at, [&](const auto& accept) {
      return inst.identity ? Query::closest(blas, world, tmax, hit, c, accept)
                           : Query::closest(blas, object_ray(inst, ray), tmax, hit, c, accept);
    });
    if (found) hit.instance = i;
    return found;
  }

  template <class AlphaTest>
  bool occluded_instance(uint32_t i, const Ray& ray, const RayData& world, TraceCounters& c,
                         const AlphaTest& at) const {
    const Instance& inst = instances_[i];
    const BlasT& blas = blas_[inst.mesh];
    return with_filter(inst, at, [&](const auto& accept) {
      return inst.identity ? Query::any(blas, world, ray.tmax, c, accept)
                           : Query::any(blas, object_ray(inst, ray), ray.tmax, c, accept);
    });
  }

  std::vector<BlasT> blas_;
  std::vector<Instance> instances_;
  TlasT tlas_;
  bool use_tlas_ = false;
};

using Bvh2Accel = InstanceAccel<Blas, Bvh2Tlas, isa::Scalar>;
template <int N, class Isa = BestIsa<N>, class Test = WatertightTest>
using WideAccel = InstanceAccel<WideBlas<N>, WideTlas<N>, Isa, Test>;

extern template class InstanceAccel<Blas, Bvh2Tlas, isa::Scalar>;
extern template class InstanceAccel<WideBlas<4>, WideTlas<4>, BestIsa<4>>;
extern template class InstanceAccel<WideBlas<8>, WideTlas<8>, BestIsa<8>>;

}  // namespace tessera
