#pragma once
/// N-wide BVH (N = 4 or 8) in SoA form: a node holds its children's boxes as
/// six arrays of N floats (x/y/z min and max), so one ray is tested against
/// all children with a handful of vector instructions. Built by collapsing
/// the binary SAH BVH (largest-area child opened first), leaves referencing a
/// contiguous run of items (triangle packets for a BLAS, instances for a TLAS).
#include "accel/bvh.h"

#include <bit>
#include <cstdint>
#include <functional>
#include <vector>

namespace tessera {

/// A child reference: an inner node index, or a leaf (leaf bit, item count − 1,
/// first item).
struct WideRef {
  static constexpr uint32_t kLeafBit = 0x80000000u;
  static constexpr int kCountShift = 27;
  static constexpr uint32_t kMaxCount = 16;
  static constexpr uint32_t kMaxFirst = (1u << kCountShift) - 1;

  [[nodiscard]] static constexpr uint32_t leaf(uint32_t first, uint32_t count) {
    return kLeafBit | ((count - 1) << kCountShift) | first;
  }
  [[nodiscard]] static constexpr bool is_leaf(uint32_t ref) { return (ref & kLeafBit) != 0; }
  [[nodiscard]] static constexpr uint32_t first(uint32_t ref) { return ref & kMaxFirst; }
  [[nodiscard]] static constexpr uint32_t count(uint32_t ref) { return ((ref >> kCountShift) & 15u) + 1; }
};

template <int N>
struct alignas(N == 8 ? 32 : 16) WideNode {
  static_assert(N == 4 || N == 8);
  /// bounds[2·axis] is the min plane, bounds[2·axis + 1] the max; an unused
  /// slot is the inverted box (+inf, −inf), which no ray enters.
  float bounds[6][N];
  uint32_t child[N];
};
static_assert(sizeof(WideNode<4>) == 112);
static_assert(sizeof(WideNode<8>) == 224);

template <int N>
struct WideBvh {
  std::vector<WideNode<N>> nodes;  ///< nodes[0] is the root
  uint32_t leaves = 0;
  uint32_t depth = 0;
  /// The root's only child when that is a leaf (a mesh of a few triangles),
  /// else 0: the instance box already culled the ray, so a query may test
  /// the leaf without the root's node test.
  uint32_t root_leaf = 0;
  [[nodiscard]] bool empty() const { return nodes.empty(); }
  [[nodiscard]] size_t memory_bytes() const { return nodes.size() * sizeof(WideNode<N>); }
};

/// Makes the leaf reference for a binary leaf's primitives [first, first+count)
/// of Bvh::prim_order (the callback stores the items and returns
/// WideRef::leaf(item, n)).
using WideLeafFn = std::function<uint32_t(uint32_t first, uint32_t count)>;

/// Collapses a binary BVH into an N-wide one. Unused child slots get the
/// inverted box and `empty_ref`, a leaf of items that never report a hit (a
/// finite ray never enters an unused slot; a NaN ray may, and must not loop).
/// Throws std::length_error when a leaf reference cannot encode the items.
template <int N>
[[nodiscard]] WideBvh<N> collapse_bvh(const Bvh& bvh, const WideLeafFn& make_leaf, uint32_t empty_ref);

extern template WideBvh<4> collapse_bvh<4>(const Bvh&, const WideLeafFn&, uint32_t);
extern template WideBvh<8> collapse_bvh<8>(const Bvh&, const WideLeafFn&, uint32_t);

}  // namespace tessera
