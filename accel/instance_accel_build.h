#pragma once
/// InstanceAccel's constructor, for the translation units that instantiate a
/// layout explicitly: accel.cpp for the renderer's layouts, and code outside
/// the product that pairs a wide BLAS with another triangle test.
#include "accel/accel.h"

#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <type_traits>
#include <vector>

namespace tessera {
namespace detail {

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class B>
constexpr AccelType accel_type_of() {
  if constexpr (std::is_same_v<B, WideBlas<8>>) return AccelType::Bvh8;
  else if constexpr (std::is_same_v<B, WideBlas<4>>) return AccelType::Bvh4;
  else return AccelType::Bvh2;
}

struct BlasFigures {
  size_t nodes, leaves;
};
inline BlasFigures blas_figures(const Blas& b) {
  size_t leaves = 0;
  for (const BvhNode& n : b.bvh().nodes) leaves += n.is_leaf();
  return {b.bvh().nodes.size(), leaves};
}
template <int N>
BlasFigures blas_figures(const WideBlas<N>& b) {
  return {b.bvh().nodes.size(), b.bvh().leaves};
}

}  // namespace detail

template <class BlasT, class TlasT, class Isa, class Test>
InstanceAccel<BlasT, TlasT, Isa, Test>::InstanceAccel(const Scene& scene, TlasMode mode, AccelInfo& info)
    : instances_(scene.instances) {
  const auto t0 = std::chrono::steady_clock::now();
  // Only meshes some instance references get a BLAS built.
  std::vector<uint32_t> used;
  {
    std::vector<bool> seen(scene.meshes.size(), false);
    for (const Instance& i : scene.instances)
      if (!seen[i.mesh]) {
        seen[i.mesh] = true;
        used.push_back(i.mesh);
      }
  }
  blas_.resize(scene.meshes.size());
  // TBB hands the work out and joins it inside libtbb, where a TSan build
  // cannot see it: a release before and after each build and the acquires
  // that pair with them make the scene's hand-off to the workers and the
  // BLASes' back visible in our code (free on x86), as the tile scheduler does.
  std::atomic<size_t> handoff{0};
  handoff.store(1, std::memory_order_release);
  tbb::parallel_for(size_t(0), used.size(), [&](size_t k) {
    (void)handoff.load(std::memory_order_acquire);
    blas_[used[k]] = BlasT(scene.meshes[used[k]]);
    handoff.fetch_add(1, std::memory_order_release);
  });
  (void)handoff.load(std::memory_order_acquire);
  for (uint32_t m : used) {
    const detail::BlasFigures f = detail::blas_figures(blas_[m]);
    info.blas_count++;
    info.bvh_nodes += f.nodes;
    info.bvh_leaves += f.leaves;
    info.triangles += scene.meshes[m].triangle_count();
    info.blas_memory_bytes += blas_[m].memory_bytes();
  }
  info.memory_bytes = info.blas_memory_bytes;
  info.blas_build_seconds = detail::seconds_since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  const size_t n = instances_.size();
  auto build_tlas = [&] {
    std::vector<AABB> boxes(n);
    for (size_t i = 0; i < n; ++i) boxes[i] = instances_[i].world_bounds;
    tlas_ = TlasT(boxes);
  };
  switch (mode) {
    case TlasMode::Off:
      info.tlas_reason = "config tlas=\"off\": instances tested as a linear list";
      break;
    case TlasMode::On:
      use_tlas_ = true;
      info.tlas_reason = "config tlas=\"on\"";
      break;
    case TlasMode::Auto:
      build_tlas();
      use_tlas_ =
          tlas_cost_model_prefers_tlas(detail::accel_type_of<BlasT>(), n, tlas_.expected_node_visits(), info);
      if (!use_tlas_) tlas_ = TlasT();
      break;
  }
  use_tlas_ = use_tlas_ && n > 0;
  if (use_tlas_) {
    if (mode == TlasMode::On) build_tlas();
    info.bvh_nodes += tlas_.node_count();
    info.memory_bytes += tlas_.memory_bytes();
  }
  info.tlas_used = use_tlas_;
  info.tlas_build_seconds = detail::seconds_since(t1);
}

}  // namespace tessera
