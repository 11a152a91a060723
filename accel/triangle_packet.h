#pragma once
/// Four triangles in SoA form, tested against one ray at once. The packet
/// keeps the exact vertices (not p0 and edges): the watertight test
/// translates every vertex to the ray origin, and only then is an edge shared
/// by two triangles evaluated from bit-identical operands.
///
/// The decision is intersect_triangle()'s, exactly: the same float
/// operations (the build disables FMA contraction, so both round
/// identically) form the sheared coordinates and the float edge functions,
/// whose nonzero signs are exact. A lane is dropped where two of them differ
/// in sign; where all three are nonzero and share one, the scalar test's
/// float path (t, its error bound, the barycentrics) runs four lanes at a
/// time, so t and the barycentrics are its bits. Every other lane (an edge
/// function of zero: the ray passes within rounding of an edge or vertex,
/// and the double path with its tie rule decides; or t within its error
/// bound, refined in double from the vertices) goes to intersect_triangle()
/// itself. Unused lanes hold NaN vertices and are never tested.
#include "accel/hit_filters.h"
#include "core/simd.h"
#include "accel/triangle_intersect.h"

#include <bit>
#include <limits>
#include <type_traits>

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
  F sx, sy, sz;
  int kx, ky, kz;
  WatertightRay wr;
  explicit PacketRay(const WatertightRay& w)
      : ox(F::broadcast(w.origin[w.kx])),
        oy(F::broadcast(w.origin[w.ky])),
        oz(F::broadcast(w.origin[w.kz])),
        sx(F::broadcast(w.sx)),
        sy(F::broadcast(w.sy)),
        sz(F::broadcast(w.sz)),
        kx(w.kx),
        ky(w.ky),
        kz(w.kz),
        wr(w) {}
};

namespace detail {

/// The float stage: sheared coordinates and edge functions, and which lanes
/// are certainly inside (three nonzero edge functions of one sign, so no tie
/// rule applies) or undecided (one is zero: the ray passes near an edge or
/// vertex).
template <class Isa>
struct PacketStage {
  using F = vfloat<4, Isa>;
  F x[3], y[3], z[3], e[3];  ///< z unscaled, as intersect_triangle() before its t
  uint32_t inside = 0, near_edge = 0;
};

// The stages are forced inline: in the integrator's variant units g++ would
// otherwise leave them as calls inside the traversal loop (~4% more
// instructions per ray, measured with callgrind on cornell-bunny).
template <class Isa>
[[gnu::always_inline]] inline PacketStage<Isa> packet_stage(const PacketRay<Isa>& r, const TrianglePacket& p) {
  using F = vfloat<4, Isa>;
  PacketStage<Isa> st;
  for (int k = 0; k < 3; ++k) {
    // Operation for operation as intersect_triangle(): translate, then shear.
    const F px = F::load(p.v[k][r.kx]) - r.ox;
    const F py = F::load(p.v[k][r.ky]) - r.oy;
    const F pz = F::load(p.v[k][r.kz]) - r.oz;
    st.x[k] = px + r.sx * pz;
    st.y[k] = py + r.sy * pz;
    st.z[k] = pz;
  }
  const F zero = F::broadcast(0.0f);
  typename F::mask none = zero < zero;
  typename F::mask any_neg = none, any_pos = none, all_neg = zero == zero, all_pos = all_neg;
  auto edge = [&](int i, int j, F& e) __attribute__((always_inline)) {
    const F a = st.x[i] * st.y[j], b = st.y[i] * st.x[j];
    e = a - b;  // a nonzero sign is exact (see intersect_triangle)
    const auto neg = e < zero, pos = e > zero;
    any_neg = any_neg | neg;
    any_pos = any_pos | pos;
    all_neg = all_neg & neg;
    all_pos = all_pos & pos;
  };
  edge(1, 2, st.e[0]);
  edge(2, 0, st.e[1]);
  edge(0, 1, st.e[2]);
  // NaN compares false, so a NaN lane is never "inside"; it is undecided.
  // Padding lanes (NaN vertices) are dropped here; any other undecided lane
  // (a NaN ray included) goes to the scalar test, which rejects NaN.
  const F v0 = F::load(p.v[0][0]);
  const uint32_t used = (v0 == v0).to_bits();
  st.inside = (all_neg | all_pos).to_bits();
  st.near_edge = used & ~(any_neg & any_pos).to_bits() & ~st.inside;
  return st;
}

/// Lanes the scalar test might accept: all but those where two edge
/// functions certainly differ in sign (and the NaN padding lanes).
template <class Isa>
inline uint32_t packet_candidates(const PacketRay<Isa>& r, const TrianglePacket& p) {
  const PacketStage<Isa> st = packet_stage<Isa>(r, p);
  return st.inside | st.near_edge;
}

/// intersect_triangle()'s float path for the lanes certainly inside, four at
/// once, for `tmax`. Lanes it accepts are `hits` (with t and barycentrics);
/// lanes whose t is within its error bound (the scalar test then decides in
/// double from the vertices) are `refine`.
struct InteriorLanes {
  uint32_t hits = 0, refine = 0;
  alignas(16) float t[4], b1[4], b2[4];
};

template <class Isa>
[[gnu::always_inline]] inline InteriorLanes interior_lanes(const PacketStage<Isa>& st, const PacketRay<Isa>& r, float tmax) {
  using F = vfloat<4, Isa>;
  InteriorLanes out;
  const F zero = F::broadcast(0.0f);
  const F det = st.e[0] + st.e[1] + st.e[2];
  const F z0 = st.z[0] * r.sz, z1 = st.z[1] * r.sz, z2 = st.z[2] * r.sz;
  const F ts = st.e[0] * z0 + st.e[1] * z1 + st.e[2] * z2;
  const uint32_t det_neg = (det < zero).to_bits();
  const uint32_t behind = (det_neg & (ts >= zero).to_bits()) | (~det_neg & (ts <= zero).to_bits());
  const uint32_t live = st.inside & ~behind;
  if (!live) return out;
  const F t = ts / det;
  const F max_zu = vmax(vabs(st.z[0]), vmax(vabs(st.z[1]), vabs(st.z[2])));
  const F max_zt = vmax(vabs(z0), vmax(vabs(z1), vabs(z2)));
  const F max_xt = vmax(vabs(st.x[0]), vmax(vabs(st.x[1]), vabs(st.x[2])));
  const F max_yt = vmax(vabs(st.y[0]), vmax(vabs(st.y[1]), vabs(st.y[2])));
  const F max_e = vmax(vabs(st.e[0]), vmax(vabs(st.e[1]), vabs(st.e[2])));
  const F delta_t = t_error_bound(max_xt, max_yt, max_zu, max_zt, max_e, vabs(F::broadcast(1.0f) / det),
                                  F::broadcast(std::abs(r.wr.sx)), F::broadcast(std::abs(r.wr.sy)));
  const uint32_t certain_t = (t > delta_t).to_bits();
  out.refine = live & ~certain_t;
  out.hits = live & certain_t & (t < F::broadcast(tmax)).to_bits();
  if (out.hits) {
    t.store(out.t);
    (st.e[1] / det).store(out.b1);
    (st.e[2] / det).store(out.b2);
  }
  return out;
}

inline TriangleHit lane_hit(const InteriorLanes& in, int i) { return {in.t[i], in.b1[i], in.b2[i]}; }

}  // namespace detail

struct PacketHit {
  int lane = 0;
  float t = 0.0f, b1 = 0.0f, b2 = 0.0f;
};

/// Closest accepted lane hit with t < tmax (the first such lane on ties, as
/// a scalar loop over the lanes with a shrinking tmax picks). Returns false
/// when none.
template <class Isa, class LaneFilter = AcceptAllLanes>
inline bool intersect_packet(const PacketRay<Isa>& r, const TrianglePacket& p, float tmax, PacketHit& hit,
                             const LaneFilter& accept = {}) {
  const detail::PacketStage<Isa> st = detail::packet_stage<Isa>(r, p);
  if (!(st.inside | st.near_edge)) return false;
  bool found = false;
  const auto commit = [&](int i, const TriangleHit& th) {
    if (!accept(i, th)) return;
    tmax = th.t;
    hit = {i, th.t, th.b1, th.b2};
    found = true;
  };
  const detail::InteriorLanes in =
      st.inside ? detail::interior_lanes(st, r, tmax) : detail::InteriorLanes{};
  const uint32_t scalar_lanes = st.near_edge | in.refine;
  // In lane order with the shrinking tmax, as a scalar loop decides (a hit
  // found for the packet's tmax stands for a smaller one iff t < tmax).
  for (uint32_t lanes = scalar_lanes | in.hits; lanes; lanes &= lanes - 1) {
    const int i = std::countr_zero(lanes);
    if (scalar_lanes >> i & 1u) {
      TriangleHit th;
      if (intersect_triangle(r.wr, p.vertex(i, 0), p.vertex(i, 1), p.vertex(i, 2), tmax, th)) commit(i, th);
    } else if (in.t[i] < tmax) {
      commit(i, detail::lane_hit(in, i));
    }
  }
  return found;
}

/// Any accepted lane hit with t < tmax.
template <class Isa, class LaneFilter = AcceptAllLanes>
inline bool occluded_packet(const PacketRay<Isa>& r, const TrianglePacket& p, float tmax,
                            const LaneFilter& accept = {}) {
  const detail::PacketStage<Isa> st = detail::packet_stage<Isa>(r, p);
  if (!(st.inside | st.near_edge)) return false;
  const detail::InteriorLanes in =
      st.inside ? detail::interior_lanes(st, r, tmax) : detail::InteriorLanes{};
  for (uint32_t lanes = in.hits; lanes; lanes &= lanes - 1) {
    const int i = std::countr_zero(lanes);
    if (accept(i, detail::lane_hit(in, i))) return true;
  }
  for (uint32_t lanes = st.near_edge | in.refine; lanes; lanes &= lanes - 1) {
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
