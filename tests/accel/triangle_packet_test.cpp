// The packet test is intersect_triangle() four lanes at a time: every lane
// must agree with the scalar test bit for bit (hit, t, barycentrics), for the
// scalar lanes and the SSE lanes, and NaN padding lanes must never hit.
#include "core/pcg32.h"
#include "accel/triangle_packet.h"

#include <gtest/gtest.h>

#include <bit>

namespace tessera {
namespace {

template <class Isa>
void check_packets() {
  Pcg32 rng(8, 8);
  auto u = [&] { return rng.next_float(); };
  auto v3 = [&] { return vec3(u(), u(), u()) - 0.5f; };
  size_t hits = 0;
  for (int iter = 0; iter < 20000; ++iter) {
    TrianglePacket p;
    vec3 tri[4][3];
    const int used = 1 + iter % 4;
    for (int lane = 0; lane < 4; ++lane) {
      for (vec3& q : tri[lane]) q = v3();
      if (iter % 3 == 0) tri[lane][2] = glm::mix(tri[lane][0], tri[lane][1], u());  // degenerate
      if (lane < used) p.set(lane, tri[lane][0], tri[lane][1], tri[lane][2]);
      else p.clear(lane);
    }
    const vec3 o = 2.0f * v3();
    vec3 d = (iter % 2 ? tri[iter % used][0] : v3()) - o;
    if (iter % 11 == 0) d.y = 0.0f;
    const float tmax = iter % 5 == 0 ? 0.5f + u() : kInfinity;
    const WatertightRay wr(o, d);
    // Scalar reference: the first lane with the smallest t wins.
    int best = -1;
    TriangleHit best_hit{};
    float tm = tmax;
    for (int lane = 0; lane < used; ++lane) {
      TriangleHit th;
      if (intersect_triangle(wr, tri[lane][0], tri[lane][1], tri[lane][2], tm, th)) {
        best = lane;
        best_hit = th;
        tm = th.t;
      }
    }
    const PacketRay<Isa> pr(wr);
    PacketHit ph;
    const bool hit = intersect_packet<Isa>(pr, p, tmax, ph);
    ASSERT_EQ(hit, best >= 0) << "iteration " << iter;
    ASSERT_EQ(occluded_packet<Isa>(pr, p, tmax), best >= 0) << "iteration " << iter;
    if (!hit) continue;
    ++hits;
    ASSERT_EQ(ph.lane, best) << "iteration " << iter;
    ASSERT_EQ(std::bit_cast<uint32_t>(ph.t), std::bit_cast<uint32_t>(best_hit.t)) << "iteration " << iter;
    ASSERT_EQ(std::bit_cast<uint32_t>(ph.b1), std::bit_cast<uint32_t>(best_hit.b1)) << "iteration " << iter;
    ASSERT_EQ(std::bit_cast<uint32_t>(ph.b2), std::bit_cast<uint32_t>(best_hit.b2)) << "iteration " << iter;
  }
  EXPECT_GT(hits, 2000u);
}

TEST(TrianglePacket, ScalarLanesMatchIntersectTriangle) { check_packets<isa::Scalar>(); }

TEST(TrianglePacket, SseLanesMatchIntersectTriangle) {
#if defined(__SSE2__)
  check_packets<isa::Sse>();
#else
  GTEST_SKIP() << "SSE2 not compiled in";
#endif
}

/// An exact zero edge function (the ray through a shared edge, axis-aligned
/// so the products are exact) takes the double-precision path in both.
TEST(TrianglePacket, EdgeThroughZeroTakesTheDoublePath) {
  TrianglePacket p;
  p.set(0, vec3(0, 0, 1), vec3(1, 0, 1), vec3(0, 1, 1));
  p.set(1, vec3(1, 0, 1), vec3(0, 1, 1), vec3(1, 1, 1));  // shares the edge (1,0)-(0,1)
  p.clear(2);
  p.clear(3);
  const WatertightRay wr(vec3(0.5f, 0.5f, 0), vec3(0, 0, 1));
  PacketHit ph;
  ASSERT_TRUE(intersect_packet<isa::Scalar>(PacketRay<isa::Scalar>(wr), p, kInfinity, ph));
  EXPECT_EQ(ph.t, 1.0f);
#if defined(__SSE2__)
  PacketHit ps;
  ASSERT_TRUE(intersect_packet<isa::Sse>(PacketRay<isa::Sse>(wr), p, kInfinity, ps));
  EXPECT_EQ(ps.lane, ph.lane);
  EXPECT_EQ(ps.t, ph.t);
#endif
}

/// The lane filter (the alpha test's hook) sees each accepted lane before it
/// is committed: rejecting the nearest lane leaves the next one, in both
/// closest and any-hit queries, as a scalar loop with the filter would.
TEST(TrianglePacket, LaneFilterRejectsBeforeCommit) {
  TrianglePacket p;
  for (int lane = 0; lane < 4; ++lane) {
    const float z = 1.0f + float(lane);  // lane 0 nearest
    p.set(lane, vec3(-1, -1, z), vec3(2, -1, z), vec3(-1, 2, z));
  }
  const WatertightRay wr(vec3(0.0f), vec3(0, 0, 1));
  const auto run = [&](auto isa) {
    using Isa = decltype(isa);
    const PacketRay<Isa> pr(wr);
    PacketHit ph;
    ASSERT_TRUE(intersect_packet<Isa>(pr, p, kInfinity, ph));
    EXPECT_EQ(ph.lane, 0);
    const auto skip_two = [](int lane, const TriangleHit&) { return lane >= 2; };
    ASSERT_TRUE(intersect_packet<Isa>(pr, p, kInfinity, ph, skip_two));
    EXPECT_EQ(ph.lane, 2);
    EXPECT_EQ(ph.t, 3.0f);
    const auto none = [](int, const TriangleHit&) { return false; };
    EXPECT_FALSE(intersect_packet<Isa>(pr, p, kInfinity, ph, none));
    EXPECT_FALSE(occluded_packet<Isa>(pr, p, kInfinity, none));
    EXPECT_TRUE(occluded_packet<Isa>(pr, p, kInfinity, skip_two));
    EXPECT_FALSE(occluded_packet<Isa>(pr, p, 2.5f, skip_two));  // lane 2 lies beyond tmax
  };
  run(isa::Scalar{});
#if defined(__SSE2__)
  run(isa::Sse{});
#endif
}

/// Rays through shared edges and vertices of a triangle fan, in every lane
/// order: the packet decides exactly as intersect_triangle() (the tie rule
/// gives each such ray to one triangle), here where the float edge functions
/// are within their error bound and the filter must defer to the scalar test.
TEST(TrianglePacket, SharedEdgesAndVerticesMatchTheScalarTieRule) {
  Pcg32 rng(3, 5);
  const vec3 c(0.3f, -0.2f, 2.0f);
  vec3 rim[4];
  for (int i = 0; i < 4; ++i) {
    const float a = kPi * 0.5f * float(i) + 0.3f;
    rim[i] = c + vec3(std::cos(a), std::sin(a), 0.1f * float(i));
  }
  TrianglePacket p;
  for (int i = 0; i < 4; ++i) p.set(i, c, rim[i], rim[(i + 1) % 4]);
  size_t interior = 0, interior_hits = 0;
  for (int iter = 0; iter < 4000; ++iter) {
    const vec3 o(rng.next_float() - 0.5f, rng.next_float() - 0.5f, -1.0f + rng.next_float());
    // Aim at the centre vertex, a rim vertex, or a point on a shared edge.
    const int k = iter % 3;
    const int e = int(rng.next_u32() % 4);
    const vec3 target = k == 0 ? c : k == 1 ? rim[e] : glm::mix(c, rim[e], rng.next_float());
    const WatertightRay wr(o, target - o);
    int best = -1;
    float tm = kInfinity;
    TriangleHit best_hit{};
    for (int i = 0; i < 4; ++i) {
      TriangleHit th;
      if (intersect_triangle(wr, c, rim[i], rim[(i + 1) % 4], tm, th)) {
        best = i;
        best_hit = th;
        tm = th.t;
      }
    }
    PacketHit ph;
    const bool scalar_hit = intersect_packet<isa::Scalar>(PacketRay<isa::Scalar>(wr), p, kInfinity, ph);
    ASSERT_EQ(scalar_hit, best >= 0) << iter;
#if defined(__SSE2__)
    PacketHit ps;
    ASSERT_EQ(intersect_packet<isa::Sse>(PacketRay<isa::Sse>(wr), p, kInfinity, ps), best >= 0) << iter;
    if (best >= 0) {
      EXPECT_EQ(ps.lane, best) << iter;
      EXPECT_EQ(std::bit_cast<uint32_t>(ps.t), std::bit_cast<uint32_t>(best_hit.t)) << iter;
    }
#endif
    interior += k != 1;
    interior_hits += k != 1 && best >= 0;
    if (best < 0) continue;
    EXPECT_EQ(ph.lane, best) << iter;
    EXPECT_EQ(std::bit_cast<uint32_t>(ph.t), std::bit_cast<uint32_t>(best_hit.t)) << iter;
  }
  // The centre vertex and the shared edges are interior: no ray through them
  // may slip through (rim vertices lie on the open boundary).
  EXPECT_EQ(interior_hits, interior);
}

/// The filter's soundness where it is tightest: rays aimed at points on an
/// edge (edge functions near zero), from an origin whose shear cancels most
/// of the translated coordinates, at scales from 2^-4 to 2^15. The filter
/// may keep a lane the scalar test then rejects, never drop one it accepts.
/// (Its proof needs the shear rounded identically in both, hence the build's
/// -ffp-contract=off; the double edge functions alone would not need it.)
TEST(TrianglePacket, FilterNeverDropsAScalarHitNearEdges) {
  Pcg32 rng(1, 2);
  auto u = [&] { return rng.next_float(); };
  size_t hits = 0;
  for (int it = 0; it < 300000; ++it) {
    const float s = std::ldexp(1.0f, int(rng.next_u32() % 20) - 4);
    vec3 p[3];
    for (vec3& q : p) q = s * (vec3(u(), u(), u()) - 0.5f) + vec3(100.0f * s, 0, 0);
    const vec3 o = s * 3.0f * (vec3(u(), u(), u()) - 0.5f);
    const int e = it % 3;
    const WatertightRay wr(o, glm::mix(p[e], p[(e + 1) % 3], u()) - o);
    TriangleHit th;
    const bool scalar = intersect_triangle(wr, p[0], p[1], p[2], kInfinity, th);
    TrianglePacket pk;
    pk.set(it % 4, p[0], p[1], p[2]);
    for (int l = 0; l < 4; ++l)
      if (l != it % 4) pk.clear(l);
    hits += scalar;
    const uint32_t lane = 1u << (it % 4);
    ASSERT_TRUE(!scalar || (detail::packet_candidates<isa::Scalar>(PacketRay<isa::Scalar>(wr), pk) & lane)) << it;
#if defined(__SSE2__)
    ASSERT_TRUE(!scalar || (detail::packet_candidates<isa::Sse>(PacketRay<isa::Sse>(wr), pk) & lane)) << it;
#endif
  }
  EXPECT_GT(hits, 100000u);  // about half: the tie rule gives an edge to one side
}

}  // namespace
}  // namespace tessera
