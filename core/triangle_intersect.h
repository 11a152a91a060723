#pragma once
/// Watertight ray–triangle intersection (Woop, Benthin & Wald, JCGT 2013), in
/// pbrt-v4's form: translate to the ray origin, permute so the ray's largest
/// direction component is z, shear so the ray is +z, then test the signs of
/// three 2D edge functions. No absolute epsilon anywhere: an edge shared by
/// two triangles is evaluated with the same operands for both and with its
/// exact sign (in double, see below), so a ray can not slip through; and t
/// carries a conservative error bound so a hit at t ≈ 0 (the surface the ray
/// left) is rejected at any scale.
#include "math.h"
#include "ray.h"

namespace tessera {

/// Per-ray part of the test, computed once per ray (and per instance, since
/// instances see the ray in object space).
struct WatertightRay {
  vec3 origin;
  int kx = 0, ky = 1, kz = 2;
  float sx = 0, sy = 0, sz = 1;

  WatertightRay() = default;
  explicit WatertightRay(const Ray& r) : WatertightRay(r.origin(), r.direction()) {}
  WatertightRay(const vec3& o, const vec3& d) : origin(o) {
    const vec3 ad = glm::abs(d);
    kz = max_dimension(ad);
    kx = kz + 1 == 3 ? 0 : kz + 1;
    ky = kx + 1 == 3 ? 0 : kx + 1;
    const float dz = d[kz];
    sx = -d[kx] / dz;
    sy = -d[ky] / dz;
    sz = 1.0f / dz;
  }
};

struct TriangleHit {
  float t;
  float b1, b2;  ///< barycentrics of p1 and p2 (b0 = 1 − b1 − b2)
};

/// Returns true when the ray hits the triangle at a t in (error bound, tmax).
[[nodiscard]] inline bool intersect_triangle(const WatertightRay& wr, const vec3& p0, const vec3& p1,
                                             const vec3& p2, float tmax, TriangleHit& hit) {
  vec3 p0t = p0 - wr.origin;
  vec3 p1t = p1 - wr.origin;
  vec3 p2t = p2 - wr.origin;
  p0t = vec3(p0t[wr.kx], p0t[wr.ky], p0t[wr.kz]);
  p1t = vec3(p1t[wr.kx], p1t[wr.ky], p1t[wr.kz]);
  p2t = vec3(p2t[wr.kx], p2t[wr.ky], p2t[wr.kz]);
  p0t.x += wr.sx * p0t.z;
  p0t.y += wr.sy * p0t.z;
  p1t.x += wr.sx * p1t.z;
  p1t.y += wr.sy * p1t.z;
  p2t.x += wr.sx * p2t.z;
  p2t.y += wr.sy * p2t.z;

  // Edge functions in double: the products of two floats are exact there, so
  // the one rounding of the difference keeps the exact sign, and the edge a→b
  // of one triangle is exactly the negation of b→a in its neighbour. In float
  // that fails once the compiler contracts a·b − c·d into fma(a, b, −c·d)
  // (GCC does for C++ with -march=native): the two triangles then round their
  // shared edge differently and a ray can pass between them.
  const float e0 = float(double(p1t.x) * double(p2t.y) - double(p1t.y) * double(p2t.x));
  const float e1 = float(double(p2t.x) * double(p0t.y) - double(p2t.y) * double(p0t.x));
  const float e2 = float(double(p0t.x) * double(p1t.y) - double(p0t.y) * double(p1t.x));
  if ((e0 < 0 || e1 < 0 || e2 < 0) && (e0 > 0 || e1 > 0 || e2 > 0)) return false;
  const float det = e0 + e1 + e2;
  if (det == 0.0f || !std::isfinite(det)) return false;

  p0t.z *= wr.sz;
  p1t.z *= wr.sz;
  p2t.z *= wr.sz;
  const float t_scaled = e0 * p0t.z + e1 * p1t.z + e2 * p2t.z;
  if (det < 0 && (t_scaled >= 0 || t_scaled < tmax * det)) return false;
  if (det > 0 && (t_scaled <= 0 || t_scaled > tmax * det)) return false;

  const float inv_det = 1.0f / det;
  const float t = t_scaled * inv_det;

  // Conservative bound on t's rounding error (pbrt-v4, section 6.8.4).
  const float max_zt = max_component(glm::abs(vec3(p0t.z, p1t.z, p2t.z)));
  const float delta_z = gamma(3) * max_zt;
  const float max_xt = max_component(glm::abs(vec3(p0t.x, p1t.x, p2t.x)));
  const float max_yt = max_component(glm::abs(vec3(p0t.y, p1t.y, p2t.y)));
  const float delta_x = gamma(5) * (max_xt + max_zt);
  const float delta_y = gamma(5) * (max_yt + max_zt);
  const float delta_e = 2 * (gamma(2) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
  const float max_e = max_component(glm::abs(vec3(e0, e1, e2)));
  const float delta_t =
      3 * (gamma(3) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * std::abs(inv_det);
  if (t <= delta_t) return false;
  if (t >= tmax) return false;

  hit.t = t;
  hit.b1 = e1 * inv_det;
  hit.b2 = e2 * inv_det;
  return true;
}

}  // namespace tessera
