// The packet test is intersect_triangle() four lanes at a time: every lane
// must agree with the scalar test bit for bit (hit, t, barycentrics), for the
// scalar lanes and the SSE lanes, and NaN padding lanes must never hit.
#include "pcg32.h"
#include "triangle_packet.h"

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

}  // namespace
}  // namespace tessera
