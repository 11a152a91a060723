#pragma once
/// A triangle mesh in object space: the unit a BLAS is built for and that
/// instances share.
#include "core/aabb.h"
#include "core/math.h"

#include <string>
#include <vector>

namespace tessera {

struct Mesh {
  std::string name;
  std::vector<vec3> positions;
  std::vector<uvec3> triangles;           ///< vertex indices, counter-clockwise = front
  std::vector<uint32_t> triangle_material;  ///< material index per triangle

  // Optional per-vertex attributes, indexed like `positions`. Each is empty
  // unless some primitive of the mesh has it; vertices of primitives without
  // it hold the neutral value noted.
  std::vector<vec3> normals;   ///< NORMAL, unit (0 = none: that vertex shades flat)
  std::vector<vec4> tangents;  ///< TANGENT xyz unit, w = ±1 handedness (0 = derive from UVs)
  std::vector<vec2> uv[2];     ///< TEXCOORD_0, TEXCOORD_1 (0)
  std::vector<vec4> colors;    ///< COLOR_0 as linear RGBA (1)
  bool alpha_masked = false;   ///< some triangle needs the alpha test (alphaMode MASK with varying alpha)

  [[nodiscard]] bool has_normals() const { return !normals.empty(); }
  [[nodiscard]] bool has_colors() const { return !colors.empty(); }

  [[nodiscard]] size_t triangle_count() const { return triangles.size(); }
  /// One box per triangle, in triangle order (the BVH builders' input).
  [[nodiscard]] std::vector<AABB> triangle_bounds() const {
    std::vector<AABB> boxes(triangles.size());
    for (size_t i = 0; i < triangles.size(); ++i) {
      boxes[i].extend(positions[triangles[i].x]);
      boxes[i].extend(positions[triangles[i].y]);
      boxes[i].extend(positions[triangles[i].z]);
    }
    return boxes;
  }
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
