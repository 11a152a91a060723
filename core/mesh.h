#pragma once
/// A triangle mesh in object space: the unit a BLAS is built for and that
/// instances share.
#include "aabb.h"
#include "math.h"

#include <string>
#include <vector>

namespace tessera {

struct Mesh {
  std::string name;
  std::vector<vec3> positions;
  std::vector<uvec3> triangles;           ///< vertex indices, counter-clockwise = front
  std::vector<uint32_t> triangle_material;  ///< material index per triangle

  [[nodiscard]] size_t triangle_count() const { return triangles.size(); }
  [[nodiscard]] AABB bounds() const {
    // Over referenced vertices only: unreferenced ones may be anything (even NaN).
    AABB b;
    for (const uvec3& t : triangles) {
      b.extend(positions[t.x]);
      b.extend(positions[t.y]);
      b.extend(positions[t.z]);
    }
    return b;
  }
};

}  // namespace tessera
