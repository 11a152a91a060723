#pragma once
/// The shading point of a hit, with a bound on its floating-point error so a
/// spawned ray can leave the surface without a scene-dependent epsilon
/// (pbrt-v4's error bounds, Physically Based Rendering 4th ed., 6.8).
#include "core/geometric_normal.h"
#include "scene/instance.h"
#include "scene/mesh.h"
#include "core/ray.h"
#include "accel/surface_hit.h"

namespace tessera {

struct SurfaceInteraction {
  vec3 p;         ///< world position
  vec3 p_error;   ///< per-axis bound on |p − exact point|
  vec3 ng;        ///< unit geometric normal of the front face (counter-clockwise)
  uint32_t material;
};

[[nodiscard]] inline SurfaceInteraction make_interaction(const Mesh& mesh, const Instance& inst, const SurfaceHit& h) {
  const uvec3 v = mesh.triangles[h.prim];
  const vec3& p0 = mesh.positions[v.x];
  const vec3& p1 = mesh.positions[v.y];
  const vec3& p2 = mesh.positions[v.z];
  const float b0 = 1.0f - h.b1 - h.b2;
  const vec3 po = b0 * p0 + h.b1 * p1 + h.b2 * p2;
  vec3 err = gamma(7) * (component_abs(b0 * p0) + component_abs(h.b1 * p1) + component_abs(h.b2 * p2));
  // Robust to tiny and huge triangles (a float cross product would under- or
  // overflow there and normalise to NaN). Loaded triangles are never
  // degenerate; a hand-built one gets an arbitrary finite normal.
  vec3 n_obj = geometric_normal(p0, p1, p2);
  if (n_obj == vec3(0.0f)) n_obj = vec3(0.0f, 0.0f, 1.0f);
  SurfaceInteraction si;
  si.material = mesh.triangle_material[h.prim];
  if (inst.identity) {
    si.p = po;
    si.p_error = err;
    si.ng = n_obj;
  } else {
    const mat3 m3(inst.to_world);
    const mat3 am(component_abs(m3[0]), component_abs(m3[1]), component_abs(m3[2]));
    si.p = vec3(inst.to_world * vec4(po, 1.0f));
    // Error of the transformed point: the input error carried through |M|,
    // plus the rounding of the transform itself.
    si.p_error = (1.0f + gamma(3)) * (am * err) + gamma(3) * (am * component_abs(po) + component_abs(vec3(inst.to_world[3])));
    si.ng = transform_normal(inst.normal_to_world, n_obj);
  }
  return si;
}

/// Origin for a ray leaving `p` in direction `w`: pushed off the surface along
/// the normal by the error bound, then one ulp further away.
[[nodiscard]] inline vec3 offset_ray_origin(const vec3& p, const vec3& p_error, const vec3& n, const vec3& w) {
  const float d = glm::dot(component_abs(n), p_error);
  vec3 offset = d * n;
  if (glm::dot(w, n) < 0.0f) offset = -offset;
  vec3 po = p + offset;
  for (int i = 0; i < 3; ++i) {
    if (offset[i] > 0.0f) po[i] = next_float_up(po[i]);
    else if (offset[i] < 0.0f) po[i] = next_float_down(po[i]);
  }
  return po;
}

}  // namespace tessera
