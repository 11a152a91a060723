#pragma once
/// Binary BVH in a flat array with explicit child indices (not a heap layout).
/// Leaves own a contiguous range of the primitive order produced by the build.
#include "core/aabb.h"

#include <cstdint>
#include <vector>

namespace tessera {

struct BvhNode {
  static constexpr uint32_t kLeafBit = 0x80000000u;
  vec3 lo;
  uint32_t a;  ///< inner: left child; leaf: first primitive
  vec3 hi;
  uint32_t b;  ///< inner: right child; leaf: kLeafBit | count

  [[nodiscard]] bool is_leaf() const { return (b & kLeafBit) != 0; }
  [[nodiscard]] uint32_t left() const { return a; }
  [[nodiscard]] uint32_t right() const { return b; }
  [[nodiscard]] uint32_t first() const { return a; }
  [[nodiscard]] uint32_t count() const { return b & ~kLeafBit; }
};
static_assert(sizeof(BvhNode) == 32);

struct Bvh {
  std::vector<BvhNode> nodes;     ///< nodes[0] is the root
  std::vector<uint32_t> prim_order;  ///< leaf order → original primitive index
  uint32_t max_depth = 0;

  [[nodiscard]] bool empty() const { return nodes.empty(); }
};

/// Traversal stack depth. The builder bounds the tree depth below this (it
/// falls back to a median split when SAH would go deeper), so the fixed
/// stack can never overflow.
inline constexpr int kBvhStackSize = 64;

}  // namespace tessera
