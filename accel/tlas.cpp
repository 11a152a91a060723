#include "accel/tlas.h"

#include "accel/bvh_builder.h"

namespace tessera {
namespace {

/// Instances are few and each costs a BLAS traversal: small leaves. The
/// binary TLAS keeps two per leaf; the wide ones one, so every
/// instance has its own box in a node and is entered only when the ray
/// enters that box (a wide node tests all its boxes at once anyway).
BvhBuildOptions tlas_options(int max_leaf) {
  BvhBuildOptions opt;
  opt.max_leaf_size = max_leaf;
  return opt;
}

}  // namespace

Bvh2Tlas::Bvh2Tlas(std::span<const AABB> boxes) : bvh_(build_bvh(boxes, tlas_options(2))) {}

double Bvh2Tlas::expected_node_visits() const {
  if (bvh_.nodes.empty()) return 0.0;
  const double root = AABB{bvh_.nodes[0].lo, bvh_.nodes[0].hi}.half_area();
  double sum = 0.0;
  for (const BvhNode& n : bvh_.nodes)
    if (!n.is_leaf()) sum += root > 0.0 ? AABB{n.lo, n.hi}.half_area() / root : 1.0;
  return sum;
}

template <int N>
WideTlas<N>::WideTlas(std::span<const AABB> boxes) {
  const Bvh bin = build_bvh(boxes, tlas_options(1));
  items_.push_back(kNoInstance);
  const auto make_leaf = [&](uint32_t first, uint32_t count) {
    const uint32_t begin = uint32_t(items_.size());
    for (uint32_t i = first; i < first + count; ++i) items_.push_back(bin.prim_order[i]);
    return WideRef::leaf(begin, count);
  };
  bvh_ = collapse_bvh<N>(bin, make_leaf, WideRef::leaf(0, 1));
}

template <int N>
double WideTlas<N>::expected_node_visits() const {
  if (bvh_.nodes.empty()) return 0.0;
  auto node_area = [](const WideNode<N>& n) {
    AABB b;
    for (int i = 0; i < N; ++i) {
      if (n.bounds[0][i] > n.bounds[1][i]) continue;  // unused slot
      b.extend(vec3(n.bounds[0][i], n.bounds[2][i], n.bounds[4][i]));
      b.extend(vec3(n.bounds[1][i], n.bounds[3][i], n.bounds[5][i]));
    }
    return double(b.half_area());
  };
  const double root = node_area(bvh_.nodes[0]);
  double sum = 0.0;
  for (const WideNode<N>& n : bvh_.nodes) sum += root > 0.0 ? node_area(n) / root : 1.0;
  return sum;
}

template class WideTlas<4>;
template class WideTlas<8>;

}  // namespace tessera
