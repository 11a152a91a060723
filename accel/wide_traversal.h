#pragma once
/// Traversal of the N-wide BVH: one ray against all N child boxes of a node
/// per step (SSE for 4 children, AVX2 or AVX-512 for 8, plain loops as the
/// reference), hit children visited nearest first, and every stack entry
/// carrying its entry distance so one that lies beyond the closest hit found
/// since it was pushed is dropped when popped. The leaf test is a template
/// parameter, so BLAS (triangle packets) and TLAS (instances) share the loop.
#include "accel/bvh_traversal.h"
#include "core/simd.h"
#include "accel/wide_bvh.h"

#include <bit>
#include <type_traits>
#include <utility>

namespace tessera {

/// The widest instruction set compiled in for an N-wide node.
template <int N>
using BestIsa = std::conditional_t<
    N == 4, std::conditional_t<isa::kSse, isa::Sse, isa::Scalar>,
    std::conditional_t<isa::kAvx512, isa::Avx512, std::conditional_t<isa::kAvx2, isa::Avx2, isa::Scalar>>>;

/// The lanes an ISA tag uses for N children (4 children: SSE, whatever the tag).
template <int N, class Isa>
using NodeLanes = std::conditional_t<std::is_same_v<Isa, isa::Scalar>, isa::Scalar,
                                     std::conditional_t<N == 4, isa::Sse, Isa>>;

/// The ray as the node test needs it, broadcast once per traversal.
template <int N, class Isa>
struct NodeRay {
  using F = vfloat<N, NodeLanes<N, Isa>>;
  F o[3], inv_d[3], tmin;
  int near[3];  ///< bounds row of the plane the ray enters first, per axis
  NodeRay(const vec3& origin, const vec3& inv_dir, float t_min) : tmin(F::broadcast(t_min)) {
    for (int a = 0; a < 3; ++a) {
      o[a] = F::broadcast(origin[a]);
      inv_d[a] = F::broadcast(inv_dir[a]);
      // 1/−0 = −inf: a negative zero direction enters through the max plane.
      near[a] = 2 * a + int(std::bit_cast<uint32_t>(inv_dir[a]) >> 31);
    }
  }
};

/// Slab test of all N children: bit i of the result is set when the ray's
/// [tmin, tmax] overlaps child i; tnear[i] is its entry distance. The same
/// robust arithmetic as slab_test(): (plane − o)·(1/d), far distance scaled
/// by 1 + 2γ(3), and an axis giving NaN (0·inf) left unconstrained, which the
/// NaN rule of vmin/vmax gives for free. An unused slot's inverted box always
/// misses a finite ray; a NaN ray (or one whose 1/d flushed to zero) may
/// "hit" it, so unused slots reference an empty leaf and no ray can loop.
template <int N, class Isa>
inline uint32_t intersect_children(const WideNode<N>& n, const NodeRay<N, Isa>& r, float tmax, float* tnear) {
  using F = typename NodeRay<N, Isa>::F;
  constexpr float kFarScale = 1.0f + 2.0f * gamma(3);
  F tn = r.tmin;
  F tf = F::broadcast(kInfinity);
  for (int a = 0; a < 3; ++a) {
    tn = vmax((F::load(n.bounds[r.near[a]]) - r.o[a]) * r.inv_d[a], tn);
    tf = vmin((F::load(n.bounds[r.near[a] ^ 1]) - r.o[a]) * r.inv_d[a], tf);
  }
  tf = vmin(tf * F::broadcast(kFarScale), F::broadcast(tmax));
  tn.store(tnear);
  return (tn <= tf).to_bits();
}

template <int N>
inline constexpr int kWideStackSize = kBvhStackSize * (N - 1) + 1;

/// The one traversal loop for both queries (accel/bvh_traversal.h's Query):
/// a closest-hit query visits hit children nearest first and drops popped
/// entries beyond the closest hit; an any-hit query takes the children in
/// slot order and stops at the first leaf that holds a hit.
template <Query Q, int N, class Isa, typename LeafFn>
inline bool wide_traverse(const WideBvh<N>& bvh, const NodeRay<N, Isa>& ray, float& tmax, TraversalCounters& c,
                          LeafFn&& leaf) {
  if (bvh.nodes.empty()) return false;
  struct Entry {
    uint32_t ref;
    float t;
  };
  Entry stack[kWideStackSize<N>];
  int sp = 0;
  bool hit = false;
  const WideNode<N>* nodes = bvh.nodes.data();
  alignas(32) float tn[N];
  uint32_t cur = 0;
  for (;;) {
    if (!WideRef::is_leaf(cur)) {
      const WideNode<N>& node = nodes[cur];
      c.box_tests += N;
      uint32_t mask = intersect_children<N, Isa>(node, ray, tmax, tn);
      if (mask != 0) {
        const int i0 = std::countr_zero(mask);
        mask &= mask - 1;
        if (mask == 0) {  // one child: descend without touching the stack
          cur = node.child[i0];
          continue;
        }
        if constexpr (Q == Query::Any) {  // the first now, the rest pushed, unsorted
          cur = node.child[i0];
          for (; mask; mask &= mask - 1) {
            const int i = std::countr_zero(mask);
            stack[sp++] = {node.child[i], tn[i]};
          }
          continue;
        }
        const int i1 = std::countr_zero(mask);
        mask &= mask - 1;
        if (mask == 0) {  // two: the nearer now, the farther pushed
          const bool first_near = tn[i0] <= tn[i1];
          const int near = first_near ? i0 : i1;
          const int far = first_near ? i1 : i0;
          stack[sp++] = {node.child[far], tn[far]};
          cur = node.child[near];
          continue;
        }
        // Three or more: push all, sort the pushed run by distance (nearest
        // on top), continue with the top.
        const int base = sp;
        stack[sp++] = {node.child[i0], tn[i0]};
        stack[sp++] = {node.child[i1], tn[i1]};
        for (; mask; mask &= mask - 1) {
          const int i = std::countr_zero(mask);
          const Entry e{node.child[i], tn[i]};
          int j = sp++;
          while (j > base && stack[j - 1].t < e.t) {
            stack[j] = stack[j - 1];
            --j;
          }
          stack[j] = e;
        }
        cur = stack[--sp].ref;
        continue;
      }
    } else if constexpr (Q == Query::Any) {
      if (leaf(WideRef::first(cur), WideRef::count(cur))) return true;
    } else {
      hit |= leaf(WideRef::first(cur), WideRef::count(cur), tmax);
    }
    // Pop; a closest-hit query skips entries that lie beyond the closest hit so far.
    for (;;) {
      if (sp == 0) return hit;
      const Entry e = stack[--sp];
      if (Q == Query::Any || e.t <= tmax) {
        cur = e.ref;
        break;
      }
    }
  }
}

/// Closest hit. `leaf(first, count, tmax)` tests a leaf's items and shrinks
/// `tmax` on a hit, returning whether it found one.
template <int N, class Isa, typename LeafFn>
inline bool wide_closest(const WideBvh<N>& bvh, const NodeRay<N, Isa>& ray, float& tmax, TraversalCounters& c,
                         LeafFn&& leaf) {
  return wide_traverse<Query::Closest>(bvh, ray, tmax, c, std::forward<LeafFn>(leaf));
}

/// Any hit: stops as soon as `leaf(first, count)` returns true.
template <int N, class Isa, typename LeafFn>
inline bool wide_any(const WideBvh<N>& bvh, const NodeRay<N, Isa>& ray, float tmax, TraversalCounters& c,
                     LeafFn&& leaf) {
  return wide_traverse<Query::Any>(bvh, ray, tmax, c, std::forward<LeafFn>(leaf));
}

}  // namespace tessera
