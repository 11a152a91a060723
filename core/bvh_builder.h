#pragma once
/// Binned SAH builder for the binary BVH, shared by mesh BLASes and the TLAS.
#include "bvh.h"

#include <span>

namespace tessera {

struct BvhBuildOptions {
  int bins = 16;
  int max_leaf_size = 8;
  float traversal_cost = 1.0f;  ///< relative to one primitive test
};

/// Builds a BVH over primitives given by their bounds. Primitives with empty
/// or non-finite boxes must be filtered out by the caller.
[[nodiscard]] Bvh build_bvh(std::span<const AABB> prim_bounds, const BvhBuildOptions& opt = {});

}  // namespace tessera
