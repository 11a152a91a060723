#pragma once
/// Axis-aligned bounding box and the ray slab test.
#include "core/math.h"
#include "core/ray.h"

#include <algorithm>

namespace tessera {

struct AABB {
  vec3 lo{kInfinity};
  vec3 hi{-kInfinity};

  void extend(const vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void extend(const AABB& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  [[nodiscard]] bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  [[nodiscard]] vec3 extent() const { return empty() ? vec3(0.0f) : hi - lo; }
  [[nodiscard]] vec3 center() const { return 0.5f * (lo + hi); }
  [[nodiscard]] float half_area() const {
    const vec3 e = extent();
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
  [[nodiscard]] AABB transformed(const mat4& m) const;
};

namespace detail {
/// One axis of the slab test. A NaN appears only as 0·inf: the origin lies on
/// one of this axis's planes and the direction is parallel to it, so the
/// origin is inside the closed slab and the axis constrains nothing. The
/// selects make that explicit instead of letting min/max argument order decide.
inline void slab_axis(float lo, float hi, float o, float inv_d, float& t0, float& t1) {
  constexpr float kFarScale = 1.0f + 2.0f * gamma(3);
  const float a = (lo - o) * inv_d;
  const float b = (hi - o) * inv_d;
  const bool nan = (a != a) | (b != b);
  float tn = a < b ? a : b;
  float tf = (a < b ? b : a) * kFarScale;
  tn = nan ? -kInfinity : tn;
  tf = nan ? kInfinity : tf;
  t0 = tn > t0 ? tn : t0;
  t1 = tf < t1 ? tf : t1;
}
}  // namespace detail

/// Robust slab test (unrolled over x, y, z). The far distance is scaled by
/// 1 + 2·gamma(3) (Ize 2013) so rounding never culls a box the ray grazes.
/// Returns true and the entry distance when [tmin, tmax] overlaps the box.
[[nodiscard]] inline bool slab_test(const vec3& lo, const vec3& hi, const vec3& o, const vec3& inv_d,
                                    float tmin, float tmax, float& t_entry) {
  float t0 = tmin;
  float t1 = tmax;
  detail::slab_axis(lo.x, hi.x, o.x, inv_d.x, t0, t1);
  detail::slab_axis(lo.y, hi.y, o.y, inv_d.y, t0, t1);
  detail::slab_axis(lo.z, hi.z, o.z, inv_d.z, t0, t1);
  t_entry = t0;
  return t0 <= t1;
}

[[nodiscard]] inline bool slab_test(const AABB& b, const Ray& r, float& t_entry) {
  return slab_test(b.lo, b.hi, r.origin(), r.inv_direction(), r.tmin, r.tmax, t_entry);
}

inline AABB AABB::transformed(const mat4& m) const {
  AABB out;
  if (empty()) return out;
  for (int i = 0; i < 8; ++i) {
    const vec3 c((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
    out.extend(vec3(m * vec4(c, 1.0f)));
  }
  return out;
}

}  // namespace tessera
