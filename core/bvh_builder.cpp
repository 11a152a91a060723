#include "bvh_builder.h"

#include <algorithm>
#include <numeric>

namespace tessera {
namespace {

struct BuildTask {
  uint32_t node;
  uint32_t begin, end;
  uint32_t depth;
};

struct Bin {
  AABB bounds;
  uint32_t count = 0;
};

/// Past this depth the builder splits at the object median, which halves the
/// count each level: depth stays below kBvhStackSize for any count < 2^31.
constexpr uint32_t kMedianSplitDepth = kBvhStackSize / 2;

}  // namespace

Bvh build_bvh(std::span<const AABB> prim_bounds, const BvhBuildOptions& opt) {
  Bvh bvh;
  const uint32_t n = static_cast<uint32_t>(prim_bounds.size());
  if (n == 0) return bvh;

  std::vector<vec3> centroids(n);
  for (uint32_t i = 0; i < n; ++i) centroids[i] = prim_bounds[i].center();
  std::vector<uint32_t>& order = bvh.prim_order;
  order.resize(n);
  std::iota(order.begin(), order.end(), 0u);

  bvh.nodes.reserve(2 * n / std::max(1, opt.max_leaf_size / 2) + 1);
  bvh.nodes.push_back({});
  std::vector<BuildTask> stack;
  stack.push_back({0, 0, n, 1});
  std::vector<Bin> bins(opt.bins);
  std::vector<AABB> right_bounds(opt.bins);
  std::vector<uint32_t> right_count(opt.bins);

  while (!stack.empty()) {
    const BuildTask task = stack.back();
    stack.pop_back();
    bvh.max_depth = std::max(bvh.max_depth, task.depth);

    AABB bounds, cbounds;
    for (uint32_t i = task.begin; i < task.end; ++i) {
      bounds.extend(prim_bounds[order[i]]);
      cbounds.extend(centroids[order[i]]);
    }
    const uint32_t count = task.end - task.begin;
    auto make_leaf = [&] {
      BvhNode& node = bvh.nodes[task.node];
      node.lo = bounds.lo;
      node.hi = bounds.hi;
      node.a = task.begin;
      node.b = BvhNode::kLeafBit | count;
    };
    if (count <= 2) {
      make_leaf();
      continue;
    }

    const vec3 cext = cbounds.extent();
    int best_axis = -1;
    int best_bin = -1;
    float best_cost = kInfinity;
    if (task.depth < kMedianSplitDepth) {
      for (int axis = 0; axis < 3; ++axis) {
        if (!(cext[axis] > 0.0f)) continue;
        for (Bin& b : bins) b = Bin{};
        const float scale = opt.bins / cext[axis];
        for (uint32_t i = task.begin; i < task.end; ++i) {
          const uint32_t p = order[i];
          int bi = static_cast<int>((centroids[p][axis] - cbounds.lo[axis]) * scale);
          bi = std::clamp(bi, 0, opt.bins - 1);
          bins[bi].bounds.extend(prim_bounds[p]);
          bins[bi].count++;
        }
        // Sweep from the right to get suffix areas, then from the left.
        AABB acc;
        uint32_t rc = 0;
        for (int i = opt.bins - 1; i > 0; --i) {
          acc.extend(bins[i].bounds);
          rc += bins[i].count;
          right_bounds[i] = acc;
          right_count[i] = rc;
        }
        AABB left;
        uint32_t lc = 0;
        for (int i = 0; i < opt.bins - 1; ++i) {
          left.extend(bins[i].bounds);
          lc += bins[i].count;
          if (lc == 0 || right_count[i + 1] == 0) continue;
          const float cost = lc * left.half_area() + right_count[i + 1] * right_bounds[i + 1].half_area();
          if (cost < best_cost) {
            best_cost = cost;
            best_axis = axis;
            best_bin = i;
          }
        }
      }
    }

    const float parent_area = bounds.half_area();
    const float split_cost = parent_area > 0.0f ? opt.traversal_cost + best_cost / parent_area : kInfinity;
    const bool sah_found = best_axis >= 0;
    if (sah_found && count <= static_cast<uint32_t>(opt.max_leaf_size) && split_cost >= float(count)) {
      make_leaf();
      continue;
    }

    uint32_t mid;
    if (sah_found) {
      const int axis = best_axis;
      const float scale = opt.bins / cext[axis];
      const float lo = cbounds.lo[axis];
      auto it = std::partition(order.begin() + task.begin, order.begin() + task.end, [&](uint32_t p) {
        int bi = static_cast<int>((centroids[p][axis] - lo) * scale);
        return std::clamp(bi, 0, opt.bins - 1) <= best_bin;
      });
      mid = static_cast<uint32_t>(it - order.begin());
    } else {
      // All centroids coincide, or the tree is deep: object median on the widest axis.
      if (count <= static_cast<uint32_t>(opt.max_leaf_size) && !(max_component(cext) > 0.0f)) {
        make_leaf();
        continue;
      }
      const int axis = max_dimension(cext);
      mid = task.begin + count / 2;
      std::nth_element(order.begin() + task.begin, order.begin() + mid, order.begin() + task.end,
                       [&](uint32_t x, uint32_t y) { return centroids[x][axis] < centroids[y][axis]; });
    }
    if (mid == task.begin || mid == task.end) mid = task.begin + count / 2;

    const uint32_t left = static_cast<uint32_t>(bvh.nodes.size());
    bvh.nodes.push_back({});
    bvh.nodes.push_back({});
    BvhNode& node = bvh.nodes[task.node];
    node.lo = bounds.lo;
    node.hi = bounds.hi;
    node.a = left;
    node.b = left + 1;
    stack.push_back({left + 1, mid, task.end, task.depth + 1});
    stack.push_back({left, task.begin, mid, task.depth + 1});
  }
  return bvh;
}

}  // namespace tessera
