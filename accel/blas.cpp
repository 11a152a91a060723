#include "accel/blas.h"

#include "accel/bvh_builder.h"

namespace tessera {

Blas::Blas(const Mesh& mesh) {
  const std::vector<AABB> boxes = mesh.triangle_bounds();
  for (const AABB& b : boxes) bounds_.extend(b);
  bvh_ = build_bvh(boxes);
  tris_.resize(bvh_.prim_order.size());
  for (size_t i = 0; i < tris_.size(); ++i) {
    const uvec3 t = mesh.triangles[bvh_.prim_order[i]];
    tris_[i] = {mesh.positions[t.x], mesh.positions[t.y], mesh.positions[t.z]};
  }
}

}  // namespace tessera
