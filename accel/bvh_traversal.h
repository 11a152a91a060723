#pragma once
/// Iterative traversal of the binary BVH with a fixed local stack: nearer
/// child first, and a popped node skipped when its entry distance lies beyond
/// the closest hit found since it was pushed. Shared by BLAS and TLAS; the
/// leaf test is a template parameter so no virtual call sits in the loop.
#include "accel/bvh.h"

#include <utility>

namespace tessera {

struct TraversalCounters {
  uint64_t box_tests = 0;
};

/// What a traversal looks for: the closest hit, or any hit (occlusion).
enum class Query { Closest, Any };

/// The one traversal loop, for both queries (as madmann91/bvh v2 does).
/// Closest: `leaf(first, count, tmax)` tests the leaf's primitives and
/// shrinks `tmax` on a hit; the nearer child is visited first and a popped
/// node beyond the closest hit is skipped; returns whether any leaf hit.
/// Any: `leaf(first, count)` returns whether the leaf holds a hit, which ends
/// the traversal; children in their order, nothing sorted or skipped.
template <Query Q, typename LeafFn>
inline bool bvh_traverse(const Bvh& bvh, const vec3& o, const vec3& inv_d, float tmin, float& tmax,
                         TraversalCounters& c, LeafFn&& leaf) {
  if (bvh.nodes.empty()) return false;
  struct Entry {
    uint32_t node;
    float t;
  };
  Entry stack[kBvhStackSize];
  int sp = 0;
  bool hit = false;
  const BvhNode* nodes = bvh.nodes.data();

  float t_root;
  ++c.box_tests;
  if (!slab_test(nodes[0].lo, nodes[0].hi, o, inv_d, tmin, tmax, t_root)) return false;
  uint32_t current = 0;
  for (;;) {
    const BvhNode& n = nodes[current];
    if (n.is_leaf()) {
      if constexpr (Q == Query::Any) {
        if (leaf(n.first(), n.count())) return true;
      } else {
        hit |= leaf(n.first(), n.count(), tmax);
      }
    } else {
      const BvhNode& l = nodes[n.left()];
      const BvhNode& r = nodes[n.right()];
      float tl, tr;
      c.box_tests += 2;
      const bool hl = slab_test(l.lo, l.hi, o, inv_d, tmin, tmax, tl);
      const bool hr = slab_test(r.lo, r.hi, o, inv_d, tmin, tmax, tr);
      if (hl && hr) {
        const bool left_first = Q == Query::Any || tl <= tr;
        stack[sp++] = left_first ? Entry{n.right(), tr} : Entry{n.left(), tl};
        current = left_first ? n.left() : n.right();
        continue;
      }
      if (hl || hr) {
        current = hl ? n.left() : n.right();
        continue;
      }
    }
    // Pop; a closest-hit query skips nodes whose entry lies beyond the closest hit so far.
    for (;;) {
      if (sp == 0) return hit;
      const Entry e = stack[--sp];
      if (Q == Query::Any || e.t <= tmax) {
        current = e.node;
        break;
      }
    }
  }
}

/// Closest hit (Query::Closest).
template <typename LeafFn>
inline bool bvh_closest(const Bvh& bvh, const vec3& o, const vec3& inv_d, float tmin, float& tmax,
                        TraversalCounters& c, LeafFn&& leaf) {
  return bvh_traverse<Query::Closest>(bvh, o, inv_d, tmin, tmax, c, std::forward<LeafFn>(leaf));
}

/// Any hit (Query::Any): stops as soon as `leaf(first, count)` returns true.
template <typename LeafFn>
inline bool bvh_any(const Bvh& bvh, const vec3& o, const vec3& inv_d, float tmin, float tmax, TraversalCounters& c,
                    LeafFn&& leaf) {
  return bvh_traverse<Query::Any>(bvh, o, inv_d, tmin, tmax, c, std::forward<LeafFn>(leaf));
}

}  // namespace tessera
