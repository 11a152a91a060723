#pragma once
/// A ray with its inverse direction cached: the slab test runs per node, the
/// division once per ray.
#include "core/math.h"

namespace tessera {

class Ray {
 public:
  Ray() = default;
  Ray(const vec3& origin, const vec3& direction, float tmax = kInfinity)
      : origin_(origin), tmax(tmax) {
    set_direction(direction);
  }

  void set_direction(const vec3& d) {
    dir_ = d;
    // 1/±0 = ±inf keeps the sign, which the slab test relies on.
    inv_dir_ = vec3(1.0f / d.x, 1.0f / d.y, 1.0f / d.z);
  }
  void set_origin(const vec3& o) { origin_ = o; }

  [[nodiscard]] const vec3& origin() const { return origin_; }
  [[nodiscard]] const vec3& direction() const { return dir_; }
  [[nodiscard]] const vec3& inv_direction() const { return inv_dir_; }
  [[nodiscard]] vec3 at(float t) const { return origin_ + t * dir_; }

 private:
  vec3 origin_{0.0f};
  vec3 dir_{0.0f, 0.0f, -1.0f};
  vec3 inv_dir_{kInfinity, kInfinity, -1.0f};

 public:
  float tmin = 0.0f;  ///< hits at t <= tmin are ignored
  float tmax = kInfinity;  ///< closest accepted hit so far (shrinks during traversal)
};

}  // namespace tessera
