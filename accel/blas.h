#pragma once
/// Bottom-level acceleration structure: one BVH per mesh, with the triangle
/// vertices copied into leaf order so a leaf's triangles are contiguous.
#include "accel/hit_filters.h"
#include "accel/bvh.h"
#include "accel/bvh_traversal.h"
#include "scene/mesh.h"
#include "accel/surface_hit.h"
#include "accel/trace_counters.h"
#include "accel/triangle_intersect.h"

namespace tessera {

struct LeafTriangle {
  vec3 p0, p1, p2;  ///< exact vertices: watertightness needs shared edges bit-identical
};

class Blas {
 public:
  Blas() = default;
  explicit Blas(const Mesh& mesh);

  /// Closest hit in object space; `tmax` shrinks on a hit.
  template <typename HitFilter = AcceptAllHits>
  bool intersect(const vec3& o, const vec3& d, const vec3& inv_d, float& tmax, SurfaceHit& hit,
                 TraceCounters& c, const HitFilter& accept = {}) const {
    const WatertightRay wr(o, d);
    TraversalCounters tc;
    const bool found = bvh_closest(bvh_, o, inv_d, 0.0f, tmax, tc, [&](uint32_t first, uint32_t count, float& tm) {
      bool any = false;
      c.triangle_tests += count;
      for (uint32_t i = first; i < first + count; ++i) {
        const LeafTriangle& tri = tris_[i];
        TriangleHit th;
        if (intersect_triangle(wr, tri.p0, tri.p1, tri.p2, tm, th) && accept(bvh_.prim_order[i], th)) {
          tm = th.t;
          hit.t = th.t;
          hit.b1 = th.b1;
          hit.b2 = th.b2;
          hit.prim = bvh_.prim_order[i];
          any = true;
        }
      }
      return any;
    });
    c.box_tests += tc.box_tests;
    return found;
  }

  /// Any hit in (0, tmax).
  template <typename HitFilter = AcceptAllHits>
  bool occluded(const vec3& o, const vec3& d, const vec3& inv_d, float tmax, TraceCounters& c,
                const HitFilter& accept = {}) const {
    const WatertightRay wr(o, d);
    TraversalCounters tc;
    const bool found = bvh_any(bvh_, o, inv_d, 0.0f, tmax, tc, [&](uint32_t first, uint32_t count) {
      for (uint32_t i = first; i < first + count; ++i) {
        ++c.triangle_tests;
        const LeafTriangle& tri = tris_[i];
        TriangleHit th;
        if (intersect_triangle(wr, tri.p0, tri.p1, tri.p2, tmax, th) && accept(bvh_.prim_order[i], th)) return true;
      }
      return false;
    });
    c.box_tests += tc.box_tests;
    return found;
  }

  [[nodiscard]] const AABB& bounds() const { return bounds_; }
  [[nodiscard]] const Bvh& bvh() const { return bvh_; }
  [[nodiscard]] size_t memory_bytes() const {
    return bvh_.nodes.size() * sizeof(BvhNode) + tris_.size() * (sizeof(LeafTriangle) + sizeof(uint32_t));
  }

 private:
  Bvh bvh_;
  std::vector<LeafTriangle> tris_;
  AABB bounds_;
};

}  // namespace tessera
