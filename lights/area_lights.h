#pragma once
/// The scene's emissive triangles in world space, sampled for next-event
/// estimation in proportion to their power (area × luminance of radiance).
#include "core/math.h"
#include "scene/scene.h"

#include <vector>

namespace tessera {

struct EmissiveTriangle {
  vec3 p0, e1, e2;  ///< world space
  vec3 normal;      ///< unit front-face normal
  float area;
  vec3 radiance;
  uint32_t instance = 0, prim = 0;  ///< where it lies (textured and alpha-masked emitters look it up)
  bool two_sided = false;           ///< doubleSided material: emits from both faces
};

/// A point sampled on the emissive triangles.
struct AreaSample {
  vec3 p;
  vec3 p_error;  ///< bound on |p − the point on the traced (instanced) triangle|
  vec3 normal;
  vec3 radiance;
  float pdf_area;  ///< selection probability × 1/area
  uint32_t instance = 0, prim = 0;
  float b1 = 0.0f, b2 = 0.0f;  ///< barycentrics of the point on the mesh triangle
  bool two_sided = false;
};

class AreaLights {
 public:
  AreaLights() = default;
  explicit AreaLights(const Scene& scene);

  [[nodiscard]] bool empty() const { return tris_.empty(); }
  [[nodiscard]] size_t size() const { return tris_.size(); }

  /// Samples a point: `u_select` picks the triangle, `u` a uniform point on it.
  [[nodiscard]] AreaSample sample(float u_select, vec2 u) const;

  /// Area-measure pdf of having sampled a point on triangle `prim` of `instance`
  /// (0 when that triangle is not a light).
  [[nodiscard]] float pdf_area(uint32_t instance, uint32_t prim) const {
    const int32_t base = instance_base_[instance];
    if (base < 0) return 0.0f;
    const int32_t local = mesh_local_[instance_mesh_[instance]][prim];
    if (local < 0) return 0.0f;
    const uint32_t li = uint32_t(base + local);
    return tris_[li].area > 0.0f ? pmf_[li] / tris_[li].area : 0.0f;  // an underflowed area was never sampled
  }

  [[nodiscard]] double total_power() const { return total_power_; }

 private:
  std::vector<EmissiveTriangle> tris_;
  std::vector<float> cdf_;  ///< size n+1, cdf_[0] = 0, cdf_[n] = 1
  std::vector<float> pmf_;
  std::vector<int32_t> instance_base_;  ///< first light of each instance, or −1
  std::vector<uint32_t> instance_mesh_;
  std::vector<std::vector<int32_t>> mesh_local_;  ///< per mesh: triangle → index among its emissive triangles, or −1
  double total_power_ = 0.0;
};

}  // namespace tessera
