#include "lights/area_lights.h"

#include "core/geometric_normal.h"

#include <algorithm>

namespace tessera {

AreaLights::AreaLights(const Scene& scene) {
  mesh_local_.resize(scene.meshes.size());
  std::vector<int32_t> emissive_count(scene.meshes.size(), 0);
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    mesh_local_[m].assign(mesh.triangle_count(), -1);
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      if (scene.materials[mesh.triangle_material[t]].emissive()) mesh_local_[m][t] = emissive_count[m]++;
    }
  }
  instance_base_.assign(scene.instances.size(), -1);
  instance_mesh_.resize(scene.instances.size());
  std::vector<double> power;
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& inst = scene.instances[i];
    instance_mesh_[i] = inst.mesh;
    if (emissive_count[inst.mesh] == 0) continue;
    const Mesh& mesh = scene.meshes[inst.mesh];
    instance_base_[i] = static_cast<int32_t>(tris_.size());
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      if (mesh_local_[inst.mesh][t] < 0) continue;
      const uvec3 v = mesh.triangles[t];
      const vec3 p0 = vec3(inst.to_world * vec4(mesh.positions[v.x], 1.0f));
      const vec3 p1 = vec3(inst.to_world * vec4(mesh.positions[v.y], 1.0f));
      const vec3 p2 = vec3(inst.to_world * vec4(mesh.positions[v.z], 1.0f));
      EmissiveTriangle et;
      et.p0 = p0;
      et.e1 = p1 - p0;
      et.e2 = p2 - p0;
      // Front face follows the object-space winding through the normal matrix,
      // which stays right when the node mirrors (negative determinant).
      // The same normal shading computes at a hit on this triangle.
      vec3 obj_n = geometric_normal(mesh.positions[v.x], mesh.positions[v.y], mesh.positions[v.z]);
      if (obj_n == vec3(0.0f)) obj_n = vec3(0.0f, 0.0f, 1.0f);
      et.normal = inst.identity ? obj_n : transform_normal(inst.normal_to_world, obj_n);
      et.area = float(0.5 * glm::length(triangle_cross(p0, p1, p2)));
      et.radiance = scene.materials[mesh.triangle_material[t]].emission;
      et.instance = uint32_t(i);
      et.prim = uint32_t(t);
      et.two_sided = scene.materials[mesh.triangle_material[t]].double_sided;
      tris_.push_back(et);
      // A degenerate light keeps its slot (indices stay aligned) with zero power.
      power.push_back(et.area > 0.0f ? double(et.area) * double(luminance(et.radiance)) : 0.0);
    }
  }
  const size_t n = tris_.size();
  double sum = 0.0;
  for (double p : power) sum += p;
  total_power_ = sum * kPi;
  if (n == 0 || !(sum > 0.0)) {
    tris_.clear();
    std::fill(instance_base_.begin(), instance_base_.end(), -1);
    return;
  }
  cdf_.resize(n + 1);
  pmf_.resize(n);
  double acc = 0.0;
  cdf_[0] = 0.0f;
  for (size_t i = 0; i < n; ++i) {
    acc += power[i];
    cdf_[i + 1] = float(acc / sum);
  }
  cdf_[n] = 1.0f;
  // The pmf is the cdf interval itself, so it is exactly the probability the
  // search below realises (never 0 for a triangle it can return).
  for (size_t i = 0; i < n; ++i) pmf_[i] = cdf_[i + 1] - cdf_[i];
}

AreaSample AreaLights::sample(float u_select, vec2 u) const {
  // First i with cdf_[i+1] > u_select; zero-power triangles have empty intervals and are never chosen.
  const auto it = std::upper_bound(cdf_.begin() + 1, cdf_.end(), u_select);
  const size_t i = std::min(size_t(it - cdf_.begin()) - 1, tris_.size() - 1);
  const EmissiveTriangle& t = tris_[i];
  // Uniform point on the triangle (square-root parameterisation).
  const float su = std::sqrt(u.x);
  const float b1 = su * (1.0f - u.y);
  const float b2 = su * u.y;
  AreaSample s;
  s.p = t.p0 + b1 * t.e1 + b2 * t.e2;
  // Interpolation error plus that of the world vertices (transformed once in
  // float, while rays meet the instance in object space): a few ulps of the
  // vertex magnitudes, generously bounded.
  s.p_error = gamma(10) * (component_abs(t.p0) + component_abs(t.p0 + t.e1) + component_abs(t.p0 + t.e2));
  s.normal = t.normal;
  s.radiance = t.radiance;
  s.pdf_area = pmf_[i] / t.area;
  s.instance = t.instance;
  s.prim = t.prim;
  s.b1 = b1;
  s.b2 = b2;
  s.two_sided = t.two_sided;
  return s;
}

}  // namespace tessera
