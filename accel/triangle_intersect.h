#pragma once
/// Watertight ray–triangle intersection (Woop, Benthin & Wald, JCGT 2013), in
/// pbrt-v4's form: translate to the ray origin, permute so the ray's largest
/// direction component is z, shear so the ray is +z, then test the signs of
/// three 2D edge functions. No absolute epsilon anywhere: an edge shared by
/// two triangles is evaluated with the same operands for both, its sign
/// exact (in float where it is nonzero, else in double), so a ray can not
/// slip through; a ray exactly on an edge
/// or vertex is given to exactly one triangle by a tie rule; and t carries a
/// conservative error bound so a hit at t ≈ 0 (the surface the ray left) is
/// rejected at any scale.
#include "core/math.h"
#include "core/ray.h"

#include <type_traits>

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
    const vec3 ad = component_abs(d);
    kz = max_dimension(ad);
    kx = kz + 1 == 3 ? 0 : kz + 1;
    ky = kx + 1 == 3 ? 0 : kx + 1;
    // One division per ray: the shear is any per-ray constant (the tests
    // take it as exact), so -d·(1/dz) serves as well as -d/dz.
    sz = 1.0f / d[kz];
    sx = -d[kx] * sz;
    sy = -d[ky] * sz;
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

namespace detail {
/// Conservative bound on the rounding error of t = ts / det (pbrt-v4, section
/// 6.8.4), from the sheared coordinates' largest magnitudes (z unscaled and
/// scaled), the largest edge function and |1/det|. One formula, so the
/// scalar and packet tests round it identically.
template <class F>
inline F t_error_bound(F max_xt, F max_yt, F max_zu, F max_zt, F max_e, F abs_inv_det, F abs_sx, F abs_sy) {
  const auto F_ = [](float x) {
    if constexpr (std::is_same_v<F, float>) return x;
    else return F::broadcast(x);
  };
  const F delta_z = F_(gamma(3)) * max_zt;
  const F delta_x = F_(gamma(5)) * (max_xt + abs_sx * max_zu);
  const F delta_y = F_(gamma(5)) * (max_yt + abs_sy * max_zu);
  const F delta_e = F_(2.0f) * (F_(gamma(2)) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
  return F_(3.0f) * (F_(gamma(3)) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * abs_inv_det;
}
}  // namespace detail

/// Returns true when the ray hits the triangle at a t in (error bound, tmax).
///
/// Two paths. The edge functions are first formed in float, whose nonzero
/// signs are exact: where all three are nonzero and share one sign, the ray
/// is certainly inside, no tie rule can apply, and the rest runs in float
/// (pbrt-v4's test: t and its error bound from the float edge functions).
/// Where one is zero (the ray passes within rounding of an edge or vertex)
/// every step is decided in double, where a zero is a true zero and the tie
/// rule breaks it.
/// triangle_packet.h makes the same decisions four lanes at a time.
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

  // Float edge functions. Rounding is monotonic (flushing to zero too), so
  // fl(fl(ab) − fl(cd)) is never of the opposite sign to ab − cd: a nonzero
  // float edge function has the exact sign, and only a zero one (the ray
  // passes within rounding of the edge) needs the double path. That holds
  // only without FMA contraction (fma(a, b, −fl(cd)) can flip the sign),
  // which the build disables.
  const float f0 = p1t.x * p2t.y - p1t.y * p2t.x;
  const float f1 = p2t.x * p0t.y - p2t.y * p0t.x;
  const float f2 = p0t.x * p1t.y - p0t.y * p1t.x;
  const bool neg0 = f0 < 0.0f, neg1 = f1 < 0.0f, neg2 = f2 < 0.0f;
  const bool pos0 = f0 > 0.0f, pos1 = f1 > 0.0f, pos2 = f2 > 0.0f;
  if ((neg0 || neg1 || neg2) && (pos0 || pos1 || pos2)) return false;  // certainly outside

  // The error of the sheared x = x_t + s_x·z_t is below γ5·(|x| + |s_x·z_t|)
  // in the units of the translated z, before z is scaled by 1/d_z. pbrt-v4
  // takes γ5·(|x| + |z|) with the scaled z: too large for a ray from far away
  // (|z| ≫ |s_x·z|: a camera 1e6 away then hit nothing) or with a short
  // direction (a ray to a nearby vertex slipped through), too small for a
  // long one (a shadow ray across a large scene hit the surface it left).
  const float max_zu = max_component(component_abs(vec3(p0t.z, p1t.z, p2t.z)));
  const float max_xt = max_component(component_abs(vec3(p0t.x, p1t.x, p2t.x)));
  const float max_yt = max_component(component_abs(vec3(p0t.y, p1t.y, p2t.y)));
  const float z0 = p0t.z * wr.sz, z1 = p1t.z * wr.sz, z2 = p2t.z * wr.sz;
  const float max_zt = max_component(component_abs(vec3(z0, z1, z2)));

  // t decided in double from the vertices; false when it is not positive.
  const auto refine_t = [&](float& t_out) {
    const double td = detail::refined_t(wr, p0, p1, p2);
    t_out = float(td);
    return td > 0.0 && t_out > 0.0f;
  };
  float t;
  float b1, b2;
  if ((neg0 && neg1 && neg2) || (pos0 && pos1 && pos2)) {
    // Certainly inside: float all the way (three same-signed nonzero terms,
    // so det is nonzero; a NaN or overflow ends in the double refinement).
    const float det = f0 + f1 + f2;
    const float ts = f0 * z0 + f1 * z1 + f2 * z2;
    if (det < 0.0f ? ts >= 0.0f : ts <= 0.0f) return false;  // behind the origin
    t = ts / det;
    const float max_e = std::max(std::abs(f0), std::max(std::abs(f1), std::abs(f2)));
    const float delta_t = detail::t_error_bound(max_xt, max_yt, max_zu, max_zt, max_e, std::abs(1.0f / det),
                                                std::abs(wr.sx), std::abs(wr.sy));
    // Too close to call in float: a surface crossed right after the ray left
    // another one (near the edge of two walls, say) would be lost as a
    // self-hit. Decide it in double, where the bound is ~1e-15.
    if (!(t > delta_t) && !refine_t(t)) [[unlikely]] return false;
    if (!(t < tmax)) return false;
    b1 = f1 / det;
    b2 = f2 / det;
  } else {
    // Near an edge or vertex. Edge functions in double: a product of two
    // floats is exact there, so each edge function is its exact value rounded
    // once, whatever FMA contraction the compiler applies. An edge shared by
    // two triangles therefore gets exactly opposite values in them (no ray
    // slips between), and a zero is a true zero: the ray passes exactly
    // through the edge, and the tie rule decides.
    const double x0 = p0t.x, y0 = p0t.y, x1 = p1t.x, y1 = p1t.y, x2 = p2t.x, y2 = p2t.y;
    const double e0 = x1 * y2 - y1 * x2;
    const double e1 = x2 * y0 - y2 * x0;
    const double e2 = x0 * y1 - y0 * x1;
    if ((e0 < 0 || e1 < 0 || e2 < 0) && (e0 > 0 || e1 > 0 || e2 > 0)) return false;
    const double det = e0 + e1 + e2;
    if (!(std::abs(det) > 0.0)) return false;  // degenerate in the ray's view, or NaN
    if (e0 == 0.0 || e1 == 0.0 || e2 == 0.0) [[unlikely]] {
      const bool positive = det > 0.0;
      if ((e0 == 0.0 && !detail::owns_zero_edge(p1t, p2t, positive)) ||
          (e1 == 0.0 && !detail::owns_zero_edge(p2t, p0t, positive)) ||
          (e2 == 0.0 && !detail::owns_zero_edge(p0t, p1t, positive)))
        return false;
    }
    const double t_scaled = e0 * double(z0) + e1 * double(z1) + e2 * double(z2);
    if (det < 0 ? t_scaled >= 0 : t_scaled <= 0) return false;  // behind the origin
    // Beyond tmax: only when t is certainly positive, or the t decided in
    // double below is compared with tmax instead (so closest- and any-hit
    // queries agree on every hit).
    const bool beyond_tmax = det < 0 ? t_scaled < double(tmax) * det : t_scaled > double(tmax) * det;
    const double inv_det = 1.0 / det;
    t = float(t_scaled * inv_det);
    const float max_e = float(std::max(std::abs(e0), std::max(std::abs(e1), std::abs(e2))));
    const float delta_t = detail::t_error_bound(max_xt, max_yt, max_zu, max_zt, max_e, float(std::abs(inv_det)),
                                                std::abs(wr.sx), std::abs(wr.sy));
    if (t > delta_t && beyond_tmax) return false;
    if (!(t > delta_t) && !refine_t(t)) [[unlikely]] return false;
    if (!(t < tmax)) return false;
    b1 = float(e1 * inv_det);
    b2 = float(e2 * inv_det);
  }
  hit.t = t;
  hit.b1 = b1;
  hit.b2 = b2;
  return true;
}

}  // namespace tessera
