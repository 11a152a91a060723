#pragma once
/// Four triangles in SoA form, tested against one ray at once with the
/// watertight test of triangle_intersect.h. The packet keeps the exact
/// vertices (not p0 and edges): the test translates every vertex to the ray
/// origin, and only then is an edge shared by two triangles evaluated from
/// bit-identical operands. Each lane repeats intersect_triangle()'s
/// arithmetic operation for operation (the build disables FMA contraction, so
/// the compiler cannot fuse them differently), hence the packet and the
/// scalar test agree bit for bit on t and the barycentrics.
/// Unused lanes hold NaN vertices, which fail the determinant test.
#include "simd.h"
#include "triangle_intersect.h"

#include <limits>

namespace tessera {

struct alignas(16) TrianglePacket {
  static constexpr int kLanes = 4;
  float v[3][3][kLanes];  ///< [vertex][axis][lane]

  void set(int lane, const vec3& p0, const vec3& p1, const vec3& p2) {
    const vec3* p[3] = {&p0, &p1, &p2};
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) v[k][a][lane] = (*p[k])[a];
  }
  void clear(int lane) {
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) v[k][a][lane] = std::numeric_limits<float>::quiet_NaN();
  }
};
static_assert(sizeof(TrianglePacket) == 144);

/// The per-ray part of the packet test, broadcast once per BLAS entry.
template <class Isa>
struct PacketRay {
  using F = vfloat<4, Isa>;
  F ox, oy, oz;  ///< origin, permuted to (kx, ky, kz)
  F sx, sy, sz;
  int kx, ky, kz;
  explicit PacketRay(const WatertightRay& w)
      : ox(F::broadcast(w.origin[w.kx])),
        oy(F::broadcast(w.origin[w.ky])),
        oz(F::broadcast(w.origin[w.kz])),
        sx(F::broadcast(w.sx)),
        sy(F::broadcast(w.sy)),
        sz(F::broadcast(w.sz)),
        kx(w.kx),
        ky(w.ky),
        kz(w.kz) {}
};

namespace detail {

/// The edge functions of the lanes in `lanes`, recomputed in double as
/// intersect_triangle() does when one is exactly zero.
template <class F>
inline void edges_in_double(uint32_t lanes, const F x[3], const F y[3], F& e0, F& e1, F& e2) {
  alignas(16) float X[3][4], Y[3][4], E[3][4];
  for (int k = 0; k < 3; ++k) {
    x[k].store(X[k]);
    y[k].store(Y[k]);
  }
  e0.store(E[0]);
  e1.store(E[1]);
  e2.store(E[2]);
  for (int i = 0; i < 4; ++i) {
    if (!(lanes >> i & 1u)) continue;
    E[0][i] = float(double(X[1][i]) * double(Y[2][i]) - double(Y[1][i]) * double(X[2][i]));
    E[1][i] = float(double(X[2][i]) * double(Y[0][i]) - double(Y[2][i]) * double(X[0][i]));
    E[2][i] = float(double(X[0][i]) * double(Y[1][i]) - double(Y[0][i]) * double(X[1][i]));
  }
  e0 = F::load(E[0]);
  e1 = F::load(E[1]);
  e2 = F::load(E[2]);
}

/// Lanes that hit with t in (error bound, tmax); their t and edge functions.
template <class Isa>
inline uint32_t packet_hits(const PacketRay<Isa>& r, const TrianglePacket& p, float tmax, vfloat<4, Isa>& t_out,
                            vfloat<4, Isa>& e1_out, vfloat<4, Isa>& e2_out, vfloat<4, Isa>& inv_det_out) {
  using F = vfloat<4, Isa>;
  F x[3], y[3], z[3];
  for (int k = 0; k < 3; ++k) {
    const F px = F::load(p.v[k][r.kx]) - r.ox;
    const F py = F::load(p.v[k][r.ky]) - r.oy;
    const F pz = F::load(p.v[k][r.kz]) - r.oz;
    x[k] = px + r.sx * pz;
    y[k] = py + r.sy * pz;
    z[k] = pz;
  }
  F e0 = x[1] * y[2] - y[1] * x[2];
  F e1 = x[2] * y[0] - y[2] * x[0];
  F e2 = x[0] * y[1] - y[0] * x[1];
  const F zero = F::broadcast(0.0f);
  const uint32_t zero_lanes = ((e0 == zero) | (e1 == zero) | (e2 == zero)).to_bits();
  if (zero_lanes) [[unlikely]]
    edges_in_double(zero_lanes, x, y, e0, e1, e2);

  const auto neg = (e0 < zero) | (e1 < zero) | (e2 < zero);
  const auto pos = (e0 > zero) | (e1 > zero) | (e2 > zero);
  const F det = e0 + e1 + e2;
  // det != 0 and finite: |det| in (0, inf) also rejects NaN (padding lanes).
  const F adet = vabs(det);
  auto valid = ((zero < adet) & (adet < F::broadcast(kInfinity))).and_not(neg & pos);
  if (!valid.to_bits()) return 0;

  for (int k = 0; k < 3; ++k) z[k] = z[k] * r.sz;
  const F ts = e0 * z[0] + e1 * z[1] + e2 * z[2];
  const F tmax_det = F::broadcast(tmax) * det;
  const auto det_neg = det < zero;
  const auto bad_neg = det_neg & ((ts >= zero) | (ts < tmax_det));
  const auto bad_pos = (det > zero) & ((ts <= zero) | (ts > tmax_det));
  valid = valid.and_not(bad_neg | bad_pos);
  if (!valid.to_bits()) return 0;

  const F inv_det = F::broadcast(1.0f) / det;
  const F t = ts * inv_det;

  // Conservative bound on t's rounding error (pbrt-v4, section 6.8.4).
  const F max_zt = vmax(vmax(vabs(z[0]), vabs(z[1])), vabs(z[2]));
  const F max_xt = vmax(vmax(vabs(x[0]), vabs(x[1])), vabs(x[2]));
  const F max_yt = vmax(vmax(vabs(y[0]), vabs(y[1])), vabs(y[2]));
  const F delta_z = F::broadcast(gamma(3)) * max_zt;
  const F delta_x = F::broadcast(gamma(5)) * (max_xt + max_zt);
  const F delta_y = F::broadcast(gamma(5)) * (max_yt + max_zt);
  const F delta_e =
      F::broadcast(2.0f) * (F::broadcast(gamma(2)) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
  const F max_e = vmax(vmax(vabs(e0), vabs(e1)), vabs(e2));
  const F delta_t = F::broadcast(3.0f) *
                    (F::broadcast(gamma(3)) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * vabs(inv_det);
  valid = valid & (t > delta_t) & (t < F::broadcast(tmax));
  t_out = t;
  e1_out = e1;
  e2_out = e2;
  inv_det_out = inv_det;
  return valid.to_bits();
}

}  // namespace detail

struct PacketHit {
  int lane;
  float t, b1, b2;
};

/// Closest lane hit with t < tmax (the first such lane on ties, as a scalar
/// loop over the lanes would pick). Returns false when none.
template <class Isa>
inline bool intersect_packet(const PacketRay<Isa>& r, const TrianglePacket& p, float tmax, PacketHit& hit) {
  vfloat<4, Isa> t, e1, e2, inv_det;
  uint32_t lanes = detail::packet_hits(r, p, tmax, t, e1, e2, inv_det);
  if (!lanes) return false;
  alignas(16) float ta[4];
  t.store(ta);
  int best = std::countr_zero(lanes);
  for (lanes &= lanes - 1; lanes; lanes &= lanes - 1) {
    const int i = std::countr_zero(lanes);
    if (ta[i] < ta[best]) best = i;
  }
  alignas(16) float b1[4], b2[4], id[4];
  e1.store(b1);
  e2.store(b2);
  inv_det.store(id);
  hit = {best, ta[best], b1[best] * id[best], b2[best] * id[best]};
  return true;
}

/// Any lane hit with t < tmax.
template <class Isa>
inline bool occluded_packet(const PacketRay<Isa>& r, const TrianglePacket& p, float tmax) {
  vfloat<4, Isa> t, e1, e2, inv_det;
  return detail::packet_hits(r, p, tmax, t, e1, e2, inv_det) != 0;
}

/// The triangle ISA for a node ISA: triangles come four at a time, so every
/// vector path tests them with SSE.
template <class Isa>
using PacketIsa = std::conditional_t<std::is_same_v<Isa, isa::Scalar> || !isa::kSse, isa::Scalar, isa::Sse>;

}  // namespace tessera
