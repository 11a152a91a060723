#pragma once
/// The unit geometric normal of a triangle, shared by shading, the light
/// table and the loader's degeneracy test so all three agree on it.
#include "core/math.h"

namespace tessera {

/// Unnormalised cross(p1 − p0, p2 − p0) in double: differences and products
/// of floats are exact or rounded once there, so the result is exactly zero
/// only for a truly degenerate triangle (whatever FMA contraction the
/// compiler applies), and it neither underflows for tiny triangles nor
/// overflows for huge ones.
[[nodiscard]] inline dvec3 triangle_cross(const vec3& p0, const vec3& p1, const vec3& p2) {
  return glm::cross(dvec3(p1) - dvec3(p0), dvec3(p2) - dvec3(p0));
}

/// Unit normal of the counter-clockwise front face; (0, 0, 0) when degenerate.
[[nodiscard]] inline vec3 geometric_normal(const vec3& p0, const vec3& p1, const vec3& p2) {
  const dvec3 n = triangle_cross(p0, p1, p2);
  const double len = glm::length(n);
  return len > 0.0 ? vec3(n / len) : vec3(0.0f);
}

/// A unit normal carried through a normal matrix (inverse transpose) and
/// renormalised, in double so extreme instance scales cannot over- or underflow.
[[nodiscard]] inline vec3 transform_normal(const mat3& normal_matrix, const vec3& n) {
  const dvec3 w = glm::dmat3(normal_matrix) * dvec3(n);
  const double len = glm::length(w);
  return len > 0.0 ? vec3(w / len) : vec3(0.0f);
}

}  // namespace tessera
