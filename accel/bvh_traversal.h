#pragma once
/// Iterative traversal of the binary BVH with a fixed local stack: nearer
/// child first, and a popped node skipped when its entry distance lies beyond
/// the closest hit found since it was pushed. Shared by BLAS and TLAS; the
/// leaf test is a template parameter so no virtual call sits in the loop.
#include "accel/bvh.h"

namespace tessera {

struct TraversalCounters {
  uint64_t box_tests = 0;
};

/// Closest hit. `leaf(first, count)` tests the leaf's primitives and shrinks
/// `tmax` on a hit; traversal returns whether any leaf reported one.
template <typename LeafFn>
inline bool bvh_closest(const Bvh& bvh, const vec3& o, const vec3& inv_d, float tmin, float& tmax,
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
      hit |= leaf(n.first(), n.count(), tmax);
    } else {
      const BvhNode& l = nodes[n.left()];
      const BvhNode& r = nodes[n.right()];
      float tl, tr;
      c.box_tests += 2;
      const bool hl = slab_test(l.lo, l.hi, o, inv_d, tmin, tmax, tl);
      const bool hr = slab_test(r.lo, r.hi, o, inv_d, tmin, tmax, tr);
      if (hl && hr) {
        const bool left_first = tl <= tr;
        stack[sp++] = left_first ? Entry{n.right(), tr} : Entry{n.left(), tl};
        current = left_first ? n.left() : n.right();
        continue;
      }
      if (hl) {
        current = n.left();
        continue;
      }
      if (hr) {
        current = n.right();
        continue;
      }
    }
    // Pop, skipping nodes whose entry lies beyond the closest hit so far.
    for (;;) {
      if (sp == 0) return hit;
      const Entry e = stack[--sp];
      if (e.t <= tmax) {
        current = e.node;
        break;
      }
    }
  }
}

/// Any hit (occlusion): stops as soon as `leaf(first, count)` returns true.
template <typename LeafFn>
inline bool bvh_any(const Bvh& bvh, const vec3& o, const vec3& inv_d, float tmin, float tmax,
                    TraversalCounters& c, LeafFn&& leaf) {
  if (bvh.nodes.empty()) return false;
  uint32_t stack[kBvhStackSize];
  int sp = 0;
  const BvhNode* nodes = bvh.nodes.data();
  float t;
  ++c.box_tests;
  if (!slab_test(nodes[0].lo, nodes[0].hi, o, inv_d, tmin, tmax, t)) return false;
  uint32_t current = 0;
  for (;;) {
    const BvhNode& n = nodes[current];
    if (n.is_leaf()) {
      if (leaf(n.first(), n.count())) return true;
    } else {
      const BvhNode& l = nodes[n.left()];
      const BvhNode& r = nodes[n.right()];
      float tl, tr;
      c.box_tests += 2;
      const bool hl = slab_test(l.lo, l.hi, o, inv_d, tmin, tmax, tl);
      const bool hr = slab_test(r.lo, r.hi, o, inv_d, tmin, tmax, tr);
      if (hl && hr) {
        stack[sp++] = n.right();
        current = n.left();
        continue;
      }
      if (hl || hr) {
        current = hl ? n.left() : n.right();
        continue;
      }
    }
    if (sp == 0) return false;
    current = stack[--sp];
  }
}

}  // namespace tessera
