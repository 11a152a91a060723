#include "accel.h"

#include "bvh_builder.h"

#include <chrono>

namespace tessera {

Accel::Accel(const Scene& scene, TlasMode mode) : instances_(scene.instances) {
  const auto t0 = std::chrono::steady_clock::now();
  // Only meshes some instance references get a BLAS built.
  std::vector<bool> used(scene.meshes.size(), false);
  for (const Instance& i : scene.instances) used[i.mesh] = true;
  blas_.resize(scene.meshes.size());
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    if (!used[m]) continue;
    blas_[m] = Blas(scene.meshes[m]);
    info_.blas_count++;
    info_.bvh_nodes += blas_[m].bvh().nodes.size();
    info_.memory_bytes += blas_[m].memory_bytes();
  }

  const size_t n = instances_.size();
  switch (mode) {
    case TlasMode::Off:
      use_tlas_ = false;
      info_.tlas_reason = "config tlas=\"off\": instances tested as a linear list";
      break;
    case TlasMode::On:
      use_tlas_ = true;
      info_.tlas_reason = "config tlas=\"on\"";
      break;
    case TlasMode::Auto:
      use_tlas_ = n >= kAutoTlasMinInstances;
      info_.tlas_reason = "auto: " + std::to_string(n) + " instances " + (use_tlas_ ? ">=" : "<") + " " +
                          std::to_string(kAutoTlasMinInstances) + (use_tlas_ ? ", built a TLAS" : ", linear list is cheaper");
      break;
  }
  if (use_tlas_ && n > 0) {
    std::vector<AABB> boxes(n);
    for (size_t i = 0; i < n; ++i) boxes[i] = instances_[i].world_bounds;
    BvhBuildOptions opt;
    opt.max_leaf_size = 2;
    tlas_ = build_bvh(boxes, opt);
    info_.bvh_nodes += tlas_.nodes.size();
    info_.memory_bytes += tlas_.nodes.size() * sizeof(BvhNode) + tlas_.prim_order.size() * sizeof(uint32_t);
  }
  use_tlas_ = use_tlas_ && n > 0;
  info_.tlas_used = use_tlas_;
  info_.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace tessera
