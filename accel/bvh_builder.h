#pragma once
/// Binned SAH builder for the binary BVH, shared by mesh BLASes and the TLAS.
/// Parallel with oneTBB (subtrees above a size threshold run as tasks, the
/// top levels bin in parallel) inside whatever arena the caller runs in; the
/// result is the same tree, in the same node order, for any thread count.
#include "accel/bvh.h"

#include <span>

namespace tessera {

struct BvhBuildOptions {
  int bins = 16;
  int max_leaf_size = 8;
  float traversal_cost = 1.0f;  ///< relative to one primitive (block) test
  /// Primitives are tested in blocks of this many (the wide BVHs test 4
  /// triangles at once), so a leaf of n costs ceil(n / leaf_block) tests.
  int leaf_block = 1;
};

/// Builds a BVH over primitives given by their bounds. Primitives with empty
/// or non-finite boxes must be filtered out by the caller.
[[nodiscard]] Bvh build_bvh(std::span<const AABB> prim_bounds, const BvhBuildOptions& opt = {});

}  // namespace tessera
