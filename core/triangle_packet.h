#pragma once
/// Four triangles in SoA form, tested against one ray at once. The packet
/// keeps the exact vertices (not p0 and edges): the watertight test
/// translates every vertex to the ray origin, and only then is an edge shared
/// by two triangles evaluated from bit-identical operands.
///
/// The hit/miss decision is intersect_triangle()'s, exactly: the vector part
/// is only a conservative filter. It forms the same sheared coordinates as
/// the scalar test (same float operations; the build disables FMA
/// contraction, so both round identically) and the edge functions in float
/// with an error bound; a lane is dropped only where two edge functions have
/// certainly opposite signs, which is exactly where the scalar test's double
/// edge functions reject it too. Every other lane (the ray passes inside, or
/// near an edge or vertex, where the tie rule and the double-precision t may
/// decide) goes to intersect_triangle() itself. A lane hit is therefore the
/// scalar hit bit for bit (t, barycentrics), the tie rule included; only
/// lanes the filter cannot rule out pay for the scalar test, about one per
/// ray and leaf entered.
/// Unused lanes hold NaN vertices and are never tested.
#include "simd.h"
#include "triangle_intersect.h"

#include <bit>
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
  [[nodiscard]] vec3 vertex(int lane, int k) const { return vec3(v[k][0][lane], v[k][1][lane], v[k][2][lane]); }
};
static_assert(sizeof(TrianglePacket) == 144);

/// The per-ray part of the packet test, broadcast once per BLAS entry, with
/// the scalar test's precompute for the lanes it decides.
template <class Isa>
struct PacketRay {
  using F = vfloat<4, Isa>;
  F ox, oy, oz;  ///< origin, permuted to (kx, ky, kz)
  F sx, sy;
  int kx, ky, kz;
  WatertightRay wr;
  explicit PacketRay(const WatertightRay& w)
      : ox(F::broadcast(w.origin[w.kx])),
        oy(F::broadcast(w.origin[w.ky])),
        oz(F::broadcast(w.origin[w.kz])),
        sx(F::broadcast(w.sx)),
        sy(F::broadcast(w.sy)),
        kx(w.kx),
        ky(w.ky),
        kz(w.kz),
        wr(w) {}
};

namespace detail {

/// Bound on |float(a·b − c·d) − (a·b − c·d)| for floats a..d: two roundings
/// of the products and one of the difference (< 2.01u·(|ab| + |cd|)), with
/// margin for rounding the bound itself, plus an absolute term for products
/// flushed to zero (the renderer runs with FTZ/DAZ).
inline constexpr float kEdgeRelError = gamma(4);
inline constexpr float kEdgeAbsError = 4.0f * std::numeric_limits<float>::min();

/// Lanes the scalar test might accept: all but those where two edge
/// functions certainly differ in sign (and the NaN padding lanes).
template <class Isa>
inline uint32_t packet_candidates(const PacketRay<Isa>& r, const TrianglePacket& p) {
  using F = vfloat<4, Isa>;
  F x[3], y[3];
  for (int k = 0; k < 3; ++k) {
    // Operation for operation as intersect_triangle(): translate, then shear.
    const F px = F::load(p.v[k][r.kx]) - r.ox;
    const F py = F::load(p.v[k][r.ky]) - r.oy;
    const F pz = F::load(p.v[k][r.kz]) - r.oz;
    x[k] = px + r.sx * pz;
    y[k] = py + r.sy * pz;
  }
  const F rel = F::broadcast(kEdgeRelError), abs_err = F::broadcast(kEdgeAbsError);
  const F zero = F::broadcast(0.0f);
  auto edge = [&](int i, int j, typename F::mask& neg, typename F::mask& pos) {
    const F a = x[i] * y[j], b = y[i] * x[j];
    const F e = a - b;
    const F err = rel * (vabs(a) + vabs(b)) + abs_err;
    neg = neg | (e < zero - err);
    pos = pos | (e > err);
  };
  typename F::mask neg = zero < zero, pos = zero < zero;
  edge(1, 2, neg, pos);
  edge(2, 0, neg, pos);
  edge(0, 1, neg, pos);
  // A NaN coordinate comes from a padding lane or a NaN ray (the loader
  // drops non-finite triangles): never a hit.
  auto finite = x[0] == x[0];
  for (int k = 0; k < 3; ++k) finite = finite & (x[k] == x[k]) & (y[k] == y[k]);
  return (finite.and_not(neg & pos)).to_bits();
}

}  // namespace detail

struct PacketHit {
  int lane = 0;
  float t = 0.0f, b1 = 0.0f, b2 = 0.0f;
};

/// The default lane filter: every geometric hit counts. A filter is called
/// as accept(lane, hit) for a lane the triangle test accepted, before the
/// hit is committed (the alpha test hooks in here).
struct AcceptAllLanes {
  constexpr bool operator()(int, const TriangleHit&) const { return true; }
};

/// Closest accepted lane hit with t < tmax (the first such lane on ties, as
/// a scalar loop over the lanes picks). Returns false when none.
template <class Isa, class LaneFilter = AcceptAllLanes>
inline bool intersect_packet(const PacketRay<Isa>& r, const TrianglePacket& p, float tmax, PacketHit& hit,
                             const LaneFilter& accept = {}) {
  uint32_t lanes = detail::packet_candidates<Isa>(r, p);
  bool found = false;
  for (; lanes; lanes &= lanes - 1) {
    const int i = std::countr_zero(lanes);
    TriangleHit th;
    if (intersect_triangle(r.wr, p.vertex(i, 0), p.vertex(i, 1), p.vertex(i, 2), tmax, th) && accept(i, th)) {
      tmax = th.t;
      hit = {i, th.t, th.b1, th.b2};
      found = true;
    }
  }
  return found;
}

/// Any accepted lane hit with t < tmax.
template <class Isa, class LaneFilter = AcceptAllLanes>
inline bool occluded_packet(const PacketRay<Isa>& r, const TrianglePacket& p, float tmax,
                            const LaneFilter& accept = {}) {
  for (uint32_t lanes = detail::packet_candidates<Isa>(r, p); lanes; lanes &= lanes - 1) {
    const int i = std::countr_zero(lanes);
    TriangleHit th;
    if (intersect_triangle(r.wr, p.vertex(i, 0), p.vertex(i, 1), p.vertex(i, 2), tmax, th) && accept(i, th))
      return true;
  }
  return false;
}

/// The triangle ISA for a node ISA: triangles come four at a time, so every
/// vector path tests them with SSE.
template <class Isa>
using PacketIsa = std::conditional_t<std::is_same_v<Isa, isa::Scalar> || !isa::kSse, isa::Scalar, isa::Sse>;

}  // namespace tessera
