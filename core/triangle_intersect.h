#pragma once
/// Watertight ray–triangle intersection (Woop, Benthin & Wald, JCGT 2013), in
/// pbrt-v4's form: translate to the ray origin, permute so the ray's largest
/// direction component is z, shear so the ray is +z, then test the signs of
/// three 2D edge functions. No absolute epsilon anywhere: an edge shared by
/// two triangles is evaluated with the same operands for both, in double so
/// its sign is exact, so a ray can not slip through; a ray exactly on an edge
/// or vertex is given to exactly one triangle by a tie rule; and t carries a
/// conservative error bound so a hit at t ≈ 0 (the surface the ray left) is
/// rejected at any scale.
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

namespace detail {
/// Whether a triangle owns a ray that passes exactly through its edge a→b
/// (edge function exactly 0), decided as if the ray's origin were moved by
/// the infinitesimal (ε, −ε²) in the sheared plane (a symbolic perturbation;
/// `positive`: the triangle's edge functions are positive inside). The two
/// triangles of a shared edge see it in opposite directions, so exactly one
/// owns it; at a shared vertex, exactly one triangle of a consistently
/// oriented fan owns both of its edges there. A tie rule, like the top-left
/// rule of rasterisers: no double counts, no misses. (For a camera looking
/// down −z the perturbation points to +x and −y, the way film samples run
/// from their pixel's half-open left and top edges, so a view that exactly
/// frames an open mesh still sees it in its first column and row.)
inline bool owns_zero_edge(const vec3& a, const vec3& b, bool positive) {
  const float dx = b.x - a.x, dy = b.y - a.y;  // exact signs: a difference of floats is 0 only if they are equal
  return positive ? (dy < 0.0f || (dy == 0.0f && dx < 0.0f)) : (dy > 0.0f || (dy == 0.0f && dx > 0.0f));
}

/// Relative error bound after n rounded double operations.
constexpr double gamma_d(int n) {
  constexpr double eps = 0x1p-53;
  return n * eps / (1 - n * eps);
}

/// The hit distance recomputed in double from the same ray (its float shear
/// taken as exact) and vertices: the translated coordinates are exact there
/// and the same error analysis as in float gives a bound ~1e-15 relative.
/// Returns t when it exceeds that bound, else 0 (too close to call even in
/// double: treated as the surface the ray left).
inline double refined_t(const WatertightRay& wr, const vec3& p0, const vec3& p1, const vec3& p2) {
  const vec3* p[3] = {&p0, &p1, &p2};
  dvec3 q[3];
  double max_xy[2] = {0.0, 0.0}, max_zu = 0.0, max_z = 0.0;
  for (int k = 0; k < 3; ++k) {
    const dvec3 d = dvec3(*p[k]) - dvec3(wr.origin);
    const double x = d[wr.kx], y = d[wr.ky], z = d[wr.kz];
    q[k] = dvec3(x + double(wr.sx) * z, y + double(wr.sy) * z, z * double(wr.sz));
    max_xy[0] = std::max(max_xy[0], std::abs(q[k].x));
    max_xy[1] = std::max(max_xy[1], std::abs(q[k].y));
    max_zu = std::max(max_zu, std::abs(z));
    max_z = std::max(max_z, std::abs(q[k].z));
  }
  const double e0 = q[1].x * q[2].y - q[1].y * q[2].x;
  const double e1 = q[2].x * q[0].y - q[2].y * q[0].x;
  const double e2 = q[0].x * q[1].y - q[0].y * q[1].x;
  const double det = e0 + e1 + e2;
  if (!(std::abs(det) > 0.0)) return 0.0;
  const double t = (e0 * q[0].z + e1 * q[1].z + e2 * q[2].z) / det;
  const double dx = gamma_d(5) * (max_xy[0] + std::abs(double(wr.sx)) * max_zu);
  const double dy = gamma_d(5) * (max_xy[1] + std::abs(double(wr.sy)) * max_zu);
  const double dz = gamma_d(3) * max_z;
  const double de = 2 * (gamma_d(2) * max_xy[0] * max_xy[1] + dy * max_xy[0] + dx * max_xy[1]);
  const double max_e = std::max(std::abs(e0), std::max(std::abs(e1), std::abs(e2)));
  const double dt = 3 * (gamma_d(3) * max_e * max_z + de * max_z + dz * max_e) / std::abs(det);
  return t > dt ? t : 0.0;
}
}  // namespace detail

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

  // Edge functions in double: a product of two floats is exact there, so each
  // edge function is its exact value rounded once, whatever FMA contraction
  // the compiler applies. An edge shared by two triangles therefore gets
  // exactly opposite values in them (no ray slips between), and a zero is a
  // true zero: the ray passes exactly through the edge.
  const double x0 = p0t.x, y0 = p0t.y, x1 = p1t.x, y1 = p1t.y, x2 = p2t.x, y2 = p2t.y;
  const double e0 = x1 * y2 - y1 * x2;
  const double e1 = x2 * y0 - y2 * x0;
  const double e2 = x0 * y1 - y0 * x1;
  if ((e0 < 0 || e1 < 0 || e2 < 0) && (e0 > 0 || e1 > 0 || e2 > 0)) return false;
  const double det = e0 + e1 + e2;
  if (det == 0.0) return false;
  if (e0 == 0.0 || e1 == 0.0 || e2 == 0.0) [[unlikely]] {
    const bool positive = det > 0.0;
    if ((e0 == 0.0 && !detail::owns_zero_edge(p1t, p2t, positive)) ||
        (e1 == 0.0 && !detail::owns_zero_edge(p2t, p0t, positive)) ||
        (e2 == 0.0 && !detail::owns_zero_edge(p0t, p1t, positive)))
      return false;
  }

  // The error of the sheared x = x_t + s_x·z_t is below γ5·(|x| + |s_x·z_t|)
  // in the units of the translated z, before z is scaled by 1/d_z. pbrt-v4
  // takes γ5·(|x| + |z|) with the scaled z: too large for a ray from far away
  // (|z| ≫ |s_x·z|: a camera 1e6 away then hit nothing) or with a short
  // direction (a ray to a nearby vertex slipped through), too small for a
  // long one (a shadow ray across a large scene hit the surface it left).
  const float max_zu = max_component(glm::abs(vec3(p0t.z, p1t.z, p2t.z)));
  p0t.z *= wr.sz;
  p1t.z *= wr.sz;
  p2t.z *= wr.sz;
  const double t_scaled = e0 * double(p0t.z) + e1 * double(p1t.z) + e2 * double(p2t.z);
  if (det < 0 ? t_scaled >= 0 : t_scaled <= 0) return false;  // behind the origin
  // Beyond tmax: only when t is certainly positive, or the t decided in
  // double below is compared with tmax instead (so closest- and any-hit
  // queries agree on every hit).
  const bool beyond_tmax = det < 0 ? t_scaled < double(tmax) * det : t_scaled > double(tmax) * det;

  const double inv_det = 1.0 / det;
  float t = float(t_scaled * inv_det);

  // Conservative bound on t's rounding error (pbrt-v4, section 6.8.4).
  const float max_zt = max_component(glm::abs(vec3(p0t.z, p1t.z, p2t.z)));
  const float delta_z = gamma(3) * max_zt;
  const float max_xt = max_component(glm::abs(vec3(p0t.x, p1t.x, p2t.x)));
  const float max_yt = max_component(glm::abs(vec3(p0t.y, p1t.y, p2t.y)));
  const float delta_x = gamma(5) * (max_xt + std::abs(wr.sx) * max_zu);
  const float delta_y = gamma(5) * (max_yt + std::abs(wr.sy) * max_zu);
  const float delta_e = 2 * (gamma(2) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
  const float max_e = float(std::max(std::abs(e0), std::max(std::abs(e1), std::abs(e2))));
  const float delta_t =
      3 * (gamma(3) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * float(std::abs(inv_det));
  if (t > delta_t && beyond_tmax) return false;
  if (t <= delta_t) [[unlikely]] {
    // Too close to call in float: a surface crossed right after the ray left
    // another one (say near the edge of two walls) would be lost as a
    // possible self-hit. Decide it in double, where the bound is ~1e-15.
    const double td = detail::refined_t(wr, p0, p1, p2);
    if (!(td > 0.0)) return false;
    t = float(td);
    if (!(t > 0.0f)) return false;
  }
  if (t >= tmax) return false;

  hit.t = t;
  hit.b1 = float(e1 * inv_det);
  hit.b2 = float(e2 * inv_det);
  return true;
}

}  // namespace tessera
