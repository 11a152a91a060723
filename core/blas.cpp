#include "blas.h"

#include "bvh_builder.h"

namespace tessera {

Blas::Blas(const Mesh& mesh) {
  std::vector<AABB> boxes(mesh.triangles.size());
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const uvec3 t = mesh.triangles[i];
    AABB b;
    b.extend(mesh.positions[t.x]);
    b.extend(mesh.positions[t.y]);
    b.extend(mesh.positions[t.z]);
    boxes[i] = b;
    bounds_.extend(b);
  }
  bvh_ = build_bvh(boxes);
  tris_.resize(bvh_.prim_order.size());
  for (size_t i = 0; i < tris_.size(); ++i) {
    const uvec3 t = mesh.triangles[bvh_.prim_order[i]];
    tris_[i] = {mesh.positions[t.x], mesh.positions[t.y], mesh.positions[t.z]};
  }
}

}  // namespace tessera
