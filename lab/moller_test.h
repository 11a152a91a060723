#pragma once
/// Möller–Trumbore as the wide BLASes' triangle test (the policy of
/// accel/triangle_tests.h): the same packets as WatertightTest, with edges
/// formed per test and a fixed epsilon, so not watertight. The traversal
/// benchmark times it (`tessera bench traverse --moller`) to measure what
/// watertightness costs; the renderer never uses it.
#include "accel/instance_accel.h"
#include "accel/triangle_packet.h"

#include <bit>
#include <cstdint>
#include <type_traits>

namespace tessera {

template <class Isa>
struct MollerRay {
  using F = vfloat<4, Isa>;
  F o[3], d[3];
  MollerRay(const vec3& origin, const vec3& dir) {
    for (int a = 0; a < 3; ++a) {
      o[a] = F::broadcast(origin[a]);
      d[a] = F::broadcast(dir[a]);
    }
  }
};

struct MollerTest {
  static constexpr const char* name = "moller";
  template <class Isa>
  using RayData = MollerRay<Isa>;
  template <class Isa>
  static RayData<Isa> make(const vec3& o, const vec3& d) {
    return MollerRay<Isa>(o, d);
  }

  template <class Isa>
  static uint32_t hits(const MollerRay<Isa>& r, const TrianglePacket& p, float tmax, vfloat<4, Isa>& t,
                       vfloat<4, Isa>& u, vfloat<4, Isa>& v) {
    using F = vfloat<4, Isa>;
    F p0[3], e1[3], e2[3], tv[3];
    for (int a = 0; a < 3; ++a) {
      p0[a] = F::load(p.v[0][a]);
      e1[a] = F::load(p.v[1][a]) - p0[a];
      e2[a] = F::load(p.v[2][a]) - p0[a];
      tv[a] = r.o[a] - p0[a];
    }
    const F pv[3] = {r.d[1] * e2[2] - r.d[2] * e2[1], r.d[2] * e2[0] - r.d[0] * e2[2], r.d[0] * e2[1] - r.d[1] * e2[0]};
    const F det = e1[0] * pv[0] + e1[1] * pv[1] + e1[2] * pv[2];
    const F inv = F::broadcast(1.0f) / det;
    const F zero = F::broadcast(0.0f), one = F::broadcast(1.0f);
    u = (tv[0] * pv[0] + tv[1] * pv[1] + tv[2] * pv[2]) * inv;
    auto valid = (u >= zero) & (u <= one);
    if (!valid.to_bits()) return 0;
    const F qv[3] = {tv[1] * e1[2] - tv[2] * e1[1], tv[2] * e1[0] - tv[0] * e1[2], tv[0] * e1[1] - tv[1] * e1[0]};
    v = (r.d[0] * qv[0] + r.d[1] * qv[1] + r.d[2] * qv[2]) * inv;
    t = (e2[0] * qv[0] + e2[1] * qv[1] + e2[2] * qv[2]) * inv;
    // A fixed relative epsilon instead of an error bound: the usual, and not robust.
    valid = valid & (v >= zero) & (u + v <= one) & (t > F::broadcast(1e-6f)) & (t < F::broadcast(tmax));
    return valid.to_bits();
  }
  // No hit filter: the bench runs it on scenes without alpha test only.
  template <class Isa, class LaneFilter>
  static bool closest(const RayData<Isa>& r, const TrianglePacket& p, float tmax, PacketHit& h, const LaneFilter&) {
    static_assert(std::is_same_v<LaneFilter, AcceptAllLanes>, "MollerTest has no alpha test");
    vfloat<4, Isa> t, u, v;
    uint32_t lanes = hits(r, p, tmax, t, u, v);
    if (!lanes) return false;
    alignas(16) float ta[4], ua[4], va[4];
    t.store(ta);
    u.store(ua);
    v.store(va);
    int best = std::countr_zero(lanes);
    for (lanes &= lanes - 1; lanes; lanes &= lanes - 1) {
      const int i = std::countr_zero(lanes);
      if (ta[i] < ta[best]) best = i;
    }
    h = {best, ta[best], ua[best], va[best]};
    return true;
  }
  template <class Isa, class LaneFilter>
  static bool any(const RayData<Isa>& r, const TrianglePacket& p, float tmax, const LaneFilter&) {
    static_assert(std::is_same_v<LaneFilter, AcceptAllLanes>, "MollerTest has no alpha test");
    vfloat<4, Isa> t, u, v;
    return hits(r, p, tmax, t, u, v) != 0;
  }
};

/// bvh8 with Möller–Trumbore triangles (instantiated in lab/moller_test.cpp).
using MollerAccel = WideAccel<8, BestIsa<8>, MollerTest>;
extern template class InstanceAccel<WideBlas<8>, WideTlas<8>, BestIsa<8>, MollerTest>;

}  // namespace tessera
