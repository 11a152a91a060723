#pragma once
/// Top-level structures over instance boxes, one per accel layout, with one
/// interface: closest(ray, tmax, fn) / any(ray, fn) call fn(instance) for
/// the instances whose boxes the ray enters, nearest first for closest.
#include "accel/bvh.h"
#include "accel/bvh_traversal.h"
#include "core/ray.h"
#include "accel/wide_bvh.h"
#include "accel/wide_traversal.h"

#include <span>
#include <vector>

namespace tessera {

/// The binary TLAS: a BVH2 over the instance boxes.
class Bvh2Tlas {
 public:
  Bvh2Tlas() = default;
  explicit Bvh2Tlas(std::span<const AABB> instance_boxes);

  template <class Isa, class Fn>
  bool closest(const Ray& r, float& tmax, TraversalCounters& c, Fn&& fn) const {
    return bvh_closest(bvh_, r.origin(), r.inv_direction(), 0.0f, tmax, c,
                       [&](uint32_t first, uint32_t count, float& tm) {
                         bool any = false;
                         for (uint32_t i = first; i < first + count; ++i) any |= fn(bvh_.prim_order[i], tm);
                         return any;
                       });
  }
  template <class Isa, class Fn>
  bool any(const Ray& r, float tmax, TraversalCounters& c, Fn&& fn) const {
    return bvh_any(bvh_, r.origin(), r.inv_direction(), 0.0f, tmax, c, [&](uint32_t first, uint32_t count) {
      for (uint32_t i = first; i < first + count; ++i)
        if (fn(bvh_.prim_order[i])) return true;
      return false;
    });
  }

  /// Expected node tests per ray that enters the root (the SAH probability
  /// of each inner node, area over root area, summed) — for the cost model.
  [[nodiscard]] double expected_node_visits() const;
  [[nodiscard]] size_t node_count() const { return bvh_.nodes.size(); }
  [[nodiscard]] size_t memory_bytes() const {
    return bvh_.nodes.size() * sizeof(BvhNode) + bvh_.prim_order.size() * sizeof(uint32_t);
  }

 private:
  Bvh bvh_;
};

/// An N-wide TLAS: leaves reference runs of `items_` (instance indices);
/// items_[0] is kNoInstance, the leaf of every unused child slot.
template <int N>
class WideTlas {
 public:
  static constexpr uint32_t kNoInstance = 0xffffffffu;
  WideTlas() = default;
  explicit WideTlas(std::span<const AABB> instance_boxes);

  template <class Isa, class Fn>
  bool closest(const NodeRay<N, Isa>& r, float& tmax, TraversalCounters& c, Fn&& fn) const {
    return wide_closest<N, Isa>(bvh_, r, tmax, c, [&](uint32_t first, uint32_t count, float& tm) {
      bool any = false;
      for (uint32_t i = first; i < first + count; ++i)
        if (items_[i] != kNoInstance) any |= fn(items_[i], tm);
      return any;
    });
  }
  template <class Isa, class Fn>
  bool any(const NodeRay<N, Isa>& r, float tmax, TraversalCounters& c, Fn&& fn) const {
    return wide_any<N, Isa>(bvh_, r, tmax, c, [&](uint32_t first, uint32_t count) {
      for (uint32_t i = first; i < first + count; ++i)
        if (items_[i] != kNoInstance && fn(items_[i])) return true;
      return false;
    });
  }

  [[nodiscard]] double expected_node_visits() const;
  [[nodiscard]] size_t node_count() const { return bvh_.nodes.size(); }
  [[nodiscard]] size_t memory_bytes() const { return bvh_.memory_bytes() + items_.size() * sizeof(uint32_t); }

 private:
  WideBvh<N> bvh_;
  std::vector<uint32_t> items_;
};

extern template class WideTlas<4>;
extern template class WideTlas<8>;

}  // namespace tessera
