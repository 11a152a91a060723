#include "accel/wide_blas.h"

#include "accel/bvh_builder.h"

#include <stdexcept>

namespace tessera {

template <int N>
WideBlas<N>::WideBlas(const Mesh& mesh, const WideBuildParams& params) {
  const std::vector<AABB> boxes = mesh.triangle_bounds();
  for (const AABB& b : boxes) bounds_.extend(b);
  BvhBuildOptions opt;
  opt.max_leaf_size = params.max_leaf_size;
  opt.traversal_cost = params.traversal_cost;
  opt.leaf_block = TrianglePacket::kLanes;
  const Bvh bin = build_bvh(boxes, opt);
  constexpr uint32_t L = TrianglePacket::kLanes;
  packets_.reserve((mesh.triangles.size() + L - 1) / L * 5 / 4 + 1);
  prims_.reserve(packets_.capacity() * L);
  TrianglePacket& empty = packets_.emplace_back();
  for (uint32_t lane = 0; lane < L; ++lane) {
    empty.clear(int(lane));
    prims_.push_back(0);
  }
  const auto make_leaf = [&](uint32_t first, uint32_t count) {
    const size_t begin = packets_.size();
    for (uint32_t i = 0; i < count; i += L) {
      TrianglePacket& pk = packets_.emplace_back();
      for (uint32_t lane = 0; lane < L; ++lane) {
        if (i + lane < count) {
          const uint32_t prim = bin.prim_order[first + i + lane];
          const uvec3 t = mesh.triangles[prim];
          pk.set(int(lane), mesh.positions[t.x], mesh.positions[t.y], mesh.positions[t.z]);
          prims_.push_back(prim);
        } else {
          pk.clear(int(lane));
          prims_.push_back(0);
        }
      }
    }
    const size_t n = packets_.size() - begin;
    if (begin > WideRef::kMaxFirst || n > WideRef::kMaxCount)
      throw std::length_error("wide BLAS: mesh too large for the leaf encoding");
    return WideRef::leaf(uint32_t(begin), uint32_t(n));
  };
  bvh_ = collapse_bvh<N>(bin, make_leaf, WideRef::leaf(0, 1));
  packets_.shrink_to_fit();
  prims_.shrink_to_fit();
}

template class WideBlas<4>;
template class WideBlas<8>;

}  // namespace tessera
