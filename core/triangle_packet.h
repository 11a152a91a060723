#pragma once
/// Four triangles in SoA form, tested against one ray at once. The packet
/// keeps the exact vertices (not p0 and edges): the watertight test
/// translates every vertex to the ray origin, and only then is an edge shared
/// by two triangles evaluated from bit-identical operands.
///
/// The hit/miss decision is intersect_triangle()'s, exactly, in two stages.
/// The float stage forms the same sheared coordinates as the scalar test
/// (same float operations; the build disables FMA contraction, so both round
/// identically) and the edge functions in float with an error bound: a lane
/// is dropped where two edge functions certainly differ in sign (where the
/// scalar test's double edge functions reject it too), and is "inside" where
/// all three certainly share one sign (no tie rule can apply). Inside lanes
/// take the scalar test's remaining double-precision steps four at a time
/// (AVX), operation for operation, so t and the barycentrics are its bits.
/// Every other lane (near an edge or vertex, where the tie rule decides; or
/// t within its error bound, decided in double from the vertices) goes to
/// intersect_triangle() itself, as does every candidate without AVX.
/// Unused lanes hold NaN vertices and are never tested.
#include "simd.h"
#include "triangle_intersect.h"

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

/// Bound on |float(a·b − c·d) − (a·b − c·d)| for floats a..d: two roundings
/// of the products and one of the difference (< 2.01u·(|ab| + |cd|)), with
/// margin for rounding the bound itself, plus an absolute term for products
/// flushed to zero (the renderer runs with FTZ/DAZ).
inline constexpr float kEdgeRelError = gamma(4);
inline constexpr float kEdgeAbsError = 4.0f * std::numeric_limits<float>::min();

/// The float stage: sheared coordinates (z not yet scaled, as in
/// intersect_triangle() before its t), and which lanes are
/// certainly inside (three edge functions certainly of one sign, so no tie
/// rule applies) or undecided (the ray passes near an edge or vertex).
template <class Isa>
struct PacketStage {
  using F = vfloat<4, Isa>;
  F x[3], y[3], z[3];
  uint32_t inside = 0, near_edge = 0;
};

template <class Isa>
inline PacketStage<Isa> packet_stage(const PacketRay<Isa>& r, const TrianglePacket& p) {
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
  const F rel = F::broadcast(kEdgeRelError), abs_err = F::broadcast(kEdgeAbsError);
  const F zero = F::broadcast(0.0f);
  typename F::mask none = zero < zero;
  typename F::mask any_neg = none, any_pos = none, all_neg = zero == zero, all_pos = all_neg;
  auto edge = [&](int i, int j) {
    const F a = st.x[i] * st.y[j], b = st.y[i] * st.x[j];
    const F e = a - b;
    const F err = rel * (vabs(a) + vabs(b)) + abs_err;
    const auto neg = e < zero - err, pos = e > err;
    any_neg = any_neg | neg;
    any_pos = any_pos | pos;
    all_neg = all_neg & neg;
    all_pos = all_pos & pos;
  };
  edge(1, 2);
  edge(2, 0);
  edge(0, 1);
  // A NaN coordinate comes from a padding lane or a NaN ray (the loader
  // drops non-finite triangles): never a hit.
  auto finite = st.x[0] == st.x[0];
  for (int k = 0; k < 3; ++k) finite = finite & (st.x[k] == st.x[k]) & (st.y[k] == st.y[k]);
  const uint32_t candidates = finite.and_not(any_neg & any_pos).to_bits();
  st.inside = candidates & (all_neg | all_pos).to_bits();
  st.near_edge = candidates & ~st.inside;
  return st;
}

/// Lanes the scalar test might accept: all but those where two edge
/// functions certainly differ in sign (and the NaN padding lanes).
template <class Isa>
inline uint32_t packet_candidates(const PacketRay<Isa>& r, const TrianglePacket& p) {
  const PacketStage<Isa> st = packet_stage<Isa>(r, p);
  return st.inside | st.near_edge;
}

/// The double stage of intersect_triangle() for the lanes certainly inside,
/// four at once, operation for operation as the scalar code (double edge
/// functions, t in double, its float error bound), for `tmax`. Lanes it
/// accepts are `hits`; lanes whose t is within its error bound (the scalar
/// test then decides in double from the vertices) are `refine`. Per-lane
/// t, barycentrics and the t numerator/determinant (to re-check a smaller
/// tmax exactly) land in the arrays.
struct InteriorLanes {
  uint32_t hits = 0, refine = 0;
  alignas(16) float t[4], b1[4], b2[4];
  alignas(32) double ts[4], det[4];
};

#if defined(__AVX__)
inline InteriorLanes interior_lanes(const PacketStage<isa::Sse>& st, const PacketRay<isa::Sse>& r, float tmax) {
  using F = vfloat<4, isa::Sse>;
  InteriorLanes out;
  const __m256d X0 = _mm256_cvtps_pd(st.x[0].v), X1 = _mm256_cvtps_pd(st.x[1].v), X2 = _mm256_cvtps_pd(st.x[2].v);
  const __m256d Y0 = _mm256_cvtps_pd(st.y[0].v), Y1 = _mm256_cvtps_pd(st.y[1].v), Y2 = _mm256_cvtps_pd(st.y[2].v);
  const __m256d e0 = _mm256_sub_pd(_mm256_mul_pd(X1, Y2), _mm256_mul_pd(Y1, X2));
  const __m256d e1 = _mm256_sub_pd(_mm256_mul_pd(X2, Y0), _mm256_mul_pd(Y2, X0));
  const __m256d e2 = _mm256_sub_pd(_mm256_mul_pd(X0, Y1), _mm256_mul_pd(Y0, X1));
  const __m256d det = _mm256_add_pd(_mm256_add_pd(e0, e1), e2);
  const F max_zu = vmax(vabs(st.z[0]), vmax(vabs(st.z[1]), vabs(st.z[2])));
  const F z0 = st.z[0] * r.sz, z1 = st.z[1] * r.sz, z2 = st.z[2] * r.sz;
  const __m256d ts = _mm256_add_pd(
      _mm256_add_pd(_mm256_mul_pd(e0, _mm256_cvtps_pd(z0.v)), _mm256_mul_pd(e1, _mm256_cvtps_pd(z1.v))),
      _mm256_mul_pd(e2, _mm256_cvtps_pd(z2.v)));
  const __m256d zero = _mm256_setzero_pd();
  const __m256d det_neg = _mm256_cmp_pd(det, zero, _CMP_LT_OQ);
  const __m256d behind = _mm256_blendv_pd(_mm256_cmp_pd(ts, zero, _CMP_LE_OQ), _mm256_cmp_pd(ts, zero, _CMP_GE_OQ), det_neg);
  const __m256d tdet = _mm256_mul_pd(_mm256_set1_pd(double(tmax)), det);
  const __m256d beyond = _mm256_blendv_pd(_mm256_cmp_pd(ts, tdet, _CMP_GT_OQ), _mm256_cmp_pd(ts, tdet, _CMP_LT_OQ), det_neg);
  const __m256d inv_det = _mm256_div_pd(_mm256_set1_pd(1.0), det);
  const F t{_mm256_cvtpd_ps(_mm256_mul_pd(ts, inv_det))};
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffll));
  const F max_e{_mm256_cvtpd_ps(_mm256_max_pd(_mm256_and_pd(e0, abs_mask),
                                               _mm256_max_pd(_mm256_and_pd(e1, abs_mask), _mm256_and_pd(e2, abs_mask))))};
  const F abs_inv_det{_mm256_cvtpd_ps(_mm256_and_pd(inv_det, abs_mask))};
  // Conservative bound on t's rounding error, as intersect_triangle() forms it.
  const F max_zt = vmax(vabs(z0), vmax(vabs(z1), vabs(z2)));
  const F delta_z = F::broadcast(gamma(3)) * max_zt;
  const F max_xt = vmax(vabs(st.x[0]), vmax(vabs(st.x[1]), vabs(st.x[2])));
  const F max_yt = vmax(vabs(st.y[0]), vmax(vabs(st.y[1]), vabs(st.y[2])));
  const F delta_x = F::broadcast(gamma(5)) * (max_xt + F::broadcast(std::abs(r.wr.sx)) * max_zu);
  const F delta_y = F::broadcast(gamma(5)) * (max_yt + F::broadcast(std::abs(r.wr.sy)) * max_zu);
  const F delta_e = F::broadcast(2.0f) * (F::broadcast(gamma(2)) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
  const F delta_t =
      F::broadcast(3.0f) * (F::broadcast(gamma(3)) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * abs_inv_det;
  const uint32_t behind_bits = uint32_t(_mm256_movemask_pd(behind));
  const uint32_t beyond_bits = uint32_t(_mm256_movemask_pd(beyond));
  const uint32_t live = st.inside & ~behind_bits;
  const uint32_t certain_t = (t > delta_t).to_bits();
  out.refine = live & ~certain_t;
  out.hits = live & certain_t & ~beyond_bits & (t < F::broadcast(tmax)).to_bits();
  if (out.hits) {
    t.store(out.t);
    _mm_store_ps(out.b1, _mm256_cvtpd_ps(_mm256_mul_pd(e1, inv_det)));
    _mm_store_ps(out.b2, _mm256_cvtpd_ps(_mm256_mul_pd(e2, inv_det)));
    _mm256_store_pd(out.ts, ts);
    _mm256_store_pd(out.det, det);
  }
  return out;
}
#endif

/// Whether the vector double stage is compiled for this ISA (else the
/// scalar test decides every candidate lane).
template <class Isa>
inline constexpr bool kVectorInterior =
#if defined(__AVX__)
    std::is_same_v<Isa, isa::Sse>;
#else
    false;
#endif

inline TriangleHit lane_hit(const InteriorLanes& in, int i) { return {in.t[i], in.b1[i], in.b2[i]}; }

/// A hit the double stage found for the packet's tmax, re-checked for a
/// smaller one exactly as intersect_triangle() would decide it (its t is
/// beyond the error bound, so only the two tmax tests remain).
inline bool still_before(const InteriorLanes& in, int i, float tmax) {
  const double tdet = double(tmax) * in.det[i];
  const bool beyond = in.det[i] < 0 ? in.ts[i] < tdet : in.ts[i] > tdet;
  return !beyond && in.t[i] < tmax;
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
/// a scalar loop over the lanes with a shrinking tmax picks). Returns false
/// when none.
template <class Isa, class LaneFilter = AcceptAllLanes>
inline bool intersect_packet(const PacketRay<Isa>& r, const TrianglePacket& p, float tmax, PacketHit& hit,
                             const LaneFilter& accept = {}) {
  const detail::PacketStage<Isa> st = detail::packet_stage<Isa>(r, p);
  bool found = false;
  const auto commit = [&](int i, const TriangleHit& th) {
    if (!accept(i, th)) return;
    tmax = th.t;
    hit = {i, th.t, th.b1, th.b2};
    found = true;
  };
  const auto scalar_lane = [&](int i) {
    TriangleHit th;
    if (intersect_triangle(r.wr, p.vertex(i, 0), p.vertex(i, 1), p.vertex(i, 2), tmax, th)) commit(i, th);
  };
  if constexpr (detail::kVectorInterior<Isa>) {
    if (st.inside) {
      const detail::InteriorLanes in = detail::interior_lanes(st, r, tmax);
      const uint32_t scalar_lanes = st.near_edge | in.refine;
      // In lane order with the shrinking tmax, as a scalar loop decides.
      for (uint32_t lanes = scalar_lanes | in.hits; lanes; lanes &= lanes - 1) {
        const int i = std::countr_zero(lanes);
        if (scalar_lanes >> i & 1u) scalar_lane(i);
        else if (detail::still_before(in, i, tmax)) commit(i, detail::lane_hit(in, i));
      }
      return found;
    }
  }
  for (uint32_t lanes = st.near_edge | st.inside; lanes; lanes &= lanes - 1) scalar_lane(std::countr_zero(lanes));
  return found;
}

/// Any accepted lane hit with t < tmax.
template <class Isa, class LaneFilter = AcceptAllLanes>
inline bool occluded_packet(const PacketRay<Isa>& r, const TrianglePacket& p, float tmax,
                            const LaneFilter& accept = {}) {
  const detail::PacketStage<Isa> st = detail::packet_stage<Isa>(r, p);
  uint32_t scalar_lanes = st.near_edge | st.inside;
  if constexpr (detail::kVectorInterior<Isa>) {
    if (st.inside) {
      const detail::InteriorLanes in = detail::interior_lanes(st, r, tmax);
      for (uint32_t lanes = in.hits; lanes; lanes &= lanes - 1) {
        const int i = std::countr_zero(lanes);
        if (accept(i, detail::lane_hit(in, i))) return true;
      }
      scalar_lanes = st.near_edge | in.refine;
    }
  }
  for (uint32_t lanes = scalar_lanes; lanes; lanes &= lanes - 1) {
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
