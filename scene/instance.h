#pragma once
/// One placement of a mesh in the world (a glTF node that references a mesh).
/// Nodes that reference the same mesh share its BLAS.
#include "core/aabb.h"
#include "core/math.h"

#include <string>

namespace tessera {

struct Instance {
  uint32_t mesh = 0;
  mat4 to_world{1.0f};
  mat4 to_object{1.0f};
  mat3 normal_to_world{1.0f};  ///< inverse transpose: keeps the glTF front face under mirroring
  bool identity = true;        ///< skip the per-ray transform when the node has none
  AABB world_bounds;
  std::string name;
};

}  // namespace tessera
