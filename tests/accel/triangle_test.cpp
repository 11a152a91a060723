// Watertight ray–triangle test: rays aimed exactly at edges and vertices that
// triangles share never slip through (they hit one or both, never none), t
// and barycentrics are right, degenerate triangles never hit, and nothing in
// the test depends on an absolute epsilon (it is invariant under power-of-two
// scaling of the whole configuration).
#include "accel/triangle_intersect.h"
#include "support/random_unit.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <array>
#include <random>

namespace tessera {
namespace {

using Tri = std::array<vec3, 3>;

bool hits(const vec3& o, const vec3& d, const Tri& t, TriangleHit* out = nullptr, float tmax = kInfinity) {
  const WatertightRay wr(o, d);
  TriangleHit h{};
  const bool r = intersect_triangle(wr, t[0], t[1], t[2], tmax, h);
  if (out) *out = h;
  return r;
}

using test::random_unit;

/// Random vertex order of a triangle (rotation and reflection): the test is
/// double-sided, so winding must not matter for watertightness.
Tri shuffled(const vec3& a, const vec3& b, const vec3& c, std::mt19937& rng) {
  Tri t{a, b, c};
  std::shuffle(t.begin(), t.end(), rng);
  return t;
}

/// In double: do points p and q project to opposite sides of the line
/// through a and b, seen along d? Then the two triangles (a,b,p), (a,b,q)
/// cover both sides of their shared edge for rays along d.
bool opposite_sides_along(const dvec3& d, const dvec3& a, const dvec3& b, const dvec3& p, const dvec3& q) {
  const dvec3 n = glm::cross(d, b - a);  // normal of the plane through the edge containing d
  const double sp = glm::dot(n, p - a), sq = glm::dot(n, q - a);
  return sp * sq < 0.0 && std::abs(sp) > 1e-6 * glm::length(n) && std::abs(sq) > 1e-6 * glm::length(n);
}

TEST(TriangleIntersect, TAndBarycentricsOfASimpleHit) {
  const Tri t{vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)};
  TriangleHit h;
  ASSERT_TRUE(hits(vec3(0.25f, 0.5f, 2.0f), vec3(0, 0, -1), t, &h));
  EXPECT_FLOAT_EQ(h.t, 2.0f);
  EXPECT_FLOAT_EQ(h.b1, 0.25f);
  EXPECT_FLOAT_EQ(h.b2, 0.5f);
  // The back side is hit too (culling is the shader's business), same values.
  ASSERT_TRUE(hits(vec3(0.25f, 0.5f, -3.0f), vec3(0, 0, 2), t, &h));
  EXPECT_FLOAT_EQ(h.t, 1.5f);
  EXPECT_FLOAT_EQ(h.b1, 0.25f);
  EXPECT_FLOAT_EQ(h.b2, 0.5f);
}

TEST(TriangleIntersect, RandomHitsHaveTheRightTAndBarycentrics) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), ub(0.02f, 0.96f), ut(0.1f, 10.0f);
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    const Tri t{vec3(u(rng), u(rng), u(rng)), vec3(u(rng), u(rng), u(rng)), vec3(u(rng), u(rng), u(rng))};
    const dvec3 n = glm::cross(dvec3(t[1] - t[0]), dvec3(t[2] - t[0]));
    if (glm::length(n) < 0.05) continue;  // keep well-conditioned triangles for a tight check
    double b1 = ub(rng), b2 = ub(rng);
    if (b1 + b2 > 0.98) continue;
    const dvec3 p = (1.0 - b1 - b2) * dvec3(t[0]) + b1 * dvec3(t[1]) + b2 * dvec3(t[2]);
    const vec3 d = random_unit(rng);
    if (std::abs(glm::dot(glm::normalize(n), dvec3(d))) < 0.1) continue;  // not grazing
    const double t_want = ut(rng);
    const vec3 o = vec3(p - t_want * dvec3(d));
    TriangleHit h;
    ASSERT_TRUE(hits(o, d, t, &h)) << i;
    // Expected values for the float origin actually used, solved in double.
    const dvec3 e1 = dvec3(t[1] - t[0]), e2 = dvec3(t[2] - t[0]), s = dvec3(o) - dvec3(t[0]);
    const dvec3 pv = glm::cross(dvec3(d), e2), qv = glm::cross(s, e1);
    const double det = glm::dot(e1, pv);
    const double tt = glm::dot(e2, qv) / det, bb1 = glm::dot(s, pv) / det, bb2 = glm::dot(dvec3(d), qv) / det;
    // Float rounding of the inputs (~6e-8 relative) amplified by the
    // conditioning: twice the area, times the cosine to the ray.
    const double cond = glm::length(n) * std::abs(glm::dot(glm::normalize(n), dvec3(d)));
    EXPECT_NEAR(h.t, tt, 2e-6 * tt / cond) << i;
    EXPECT_NEAR(h.b1, bb1, 2e-6 / cond) << i;
    EXPECT_NEAR(h.b2, bb2, 2e-6 / cond) << i;
    ++checked;
  }
  EXPECT_GT(checked, 3000);
}

// Two triangles sharing an edge, in random orientations and vertex orders
// (planar quads and bent ones); rays aimed at points of the shared edge from
// directions where the two triangles lie on opposite sides of it.
// Extremely grazing views (cosine < 1e-3) are left out: there the
// conservative t error bound (pbrt-v4's), which grows as 1/cosine, rejects
// even a hit at t ≈ 16 in a triangle of size 1, a known limit of that bound
// rather than of the edge test.
/// The oracle for the float fast path: the whole decision in double from the
/// same float sheared coordinates (as intersect_triangle forms them), where
/// every edge function's sign is exact. Returns -1 when an edge function is
/// exactly zero (the tie rule decides: not this oracle's business).
int double_only_inside(const WatertightRay& wr, const Tri& t) {
  dvec3 q[3];
  for (int k = 0; k < 3; ++k) {
    const vec3 d = t[size_t(k)] - wr.origin;
    const float x = d[wr.kx], y = d[wr.ky], z = d[wr.kz];
    q[k] = dvec3(x + wr.sx * z, y + wr.sy * z, double(z * wr.sz));
  }
  double e[3];
  for (int i = 0; i < 3; ++i) {
    const dvec3 &a = q[(i + 1) % 3], &b = q[(i + 2) % 3];
    e[i] = a.x * b.y - a.y * b.x;
    if (e[i] == 0.0) return -1;
  }
  const bool inside = (e[0] > 0 && e[1] > 0 && e[2] > 0) || (e[0] < 0 && e[1] < 0 && e[2] < 0);
  if (!inside) return 0;
  const double det = e[0] + e[1] + e[2];
  const double ts = e[0] * q[0].z + e[1] * q[1].z + e[2] * q[2].z;
  return ts / det > 0.0 ? 1 : 0;
}

TEST(TriangleIntersect, FloatPathDecidesAsTheExactEdgeSigns) {
  // Rays aimed at points on an edge, pushed off it by a few ulps either way:
  // half land within the float edge functions' error bound (the double
  // path), half just outside it (the float path). Origins are far from the
  // plane, so t is never near its bound: hit or miss is the exact edge signs.
  // It also guards -ffp-contract=off: compiled with FMA contraction, ~0.6% of
  // these rays get the wrong answer.
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  size_t compared = 0, hit_count = 0, near = 0;
  for (int it = 0; it < 200000; ++it) {
    const Tri t{random_unit(rng), random_unit(rng), random_unit(rng)};
    const int edge = it % 3;
    const vec3 a = t[size_t(edge)], b = t[size_t((edge + 1) % 3)];
    const vec3 on = glm::mix(a, b, u(rng));
    const float push = std::ldexp(u(rng) - 0.5f, -18 - it % 8);  // 2^-19 .. 2^-26 of the unit size
    const vec3 centre = (t[0] + t[1] + t[2]) / 3.0f;
    const vec3 target = on + push * (centre - on);
    const vec3 o = target + 4.0f * random_unit(rng);
    const WatertightRay wr(o, target - o);
    const int want = double_only_inside(wr, t);
    if (want < 0) continue;
    TriangleHit h;
    const bool got = intersect_triangle(wr, t[0], t[1], t[2], kInfinity, h);
    ASSERT_EQ(got, want == 1) << "iteration " << it;
    ++compared;
    hit_count += got;
    near += std::abs(push) < 0x1p-22f;
  }
  EXPECT_GT(compared, 190000u);
  EXPECT_GT(hit_count, compared / 4);
  EXPECT_LT(hit_count, compared * 3 / 4);
  EXPECT_GT(near, compared / 3);
}

TEST(TriangleIntersect, RayThroughSharedEdgeHitsOneOrBothNeverNone) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), us(0.05f, 0.95f), ut(0.5f, 20.0f), bend(-0.5f, 0.5f);
  int tested = 0;
  for (int i = 0; i < 100000; ++i) {
    const vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    vec3 p(u(rng), u(rng), u(rng));
    // q: mirror p across the edge for a planar quad, optionally bent out of plane.
    const vec3 ab = glm::normalize(b - a);
    const vec3 foot = a + glm::dot(p - a, ab) * ab;
    vec3 q = foot - (p - foot) + vec3(u(rng), u(rng), u(rng)) * 0.3f;
    if (i % 2) q += glm::cross(ab, p - foot) * bend(rng);
    const Tri t1 = shuffled(a, b, p, rng), t2 = shuffled(a, b, q, rng);
    // Aim at a point of the edge; the float rounding of target and direction
    // puts the ray at most a few ulps off the edge, on either side.
    const float s = us(rng);
    const vec3 target = a + s * (b - a);
    const vec3 d = random_unit(rng);
    if (!opposite_sides_along(dvec3(d), dvec3(a), dvec3(b), dvec3(p), dvec3(q))) continue;
    auto cosine = [&](const vec3& c) { return std::abs(glm::dot(glm::normalize(glm::cross(b - a, c - a)), d)); };
    if (cosine(p) < 1e-3f || cosine(q) < 1e-3f) continue;
    const vec3 o = target - ut(rng) * d;
    const bool h1 = hits(o, d, t1), h2 = hits(o, d, t2);
    ASSERT_TRUE(h1 || h2) << "ray slipped through a shared edge, case " << i;
    ++tested;
  }
  EXPECT_GT(tested, 40000);
}

// Axis-aligned unit quads: the diagonal and the rays along it are exactly
// representable, so the ray passes exactly through the shared edge.
// A ray exactly on the shared diagonal is claimed by exactly one of the two
// triangles (the intersector's tie rule): never missed, never counted twice.
TEST(TriangleIntersect, ExactlyOnTheDiagonalOfAQuadHitsOne) {
  const vec3 a(0, 0, 0), b(1, 0, 0), c(1, 1, 0), d(0, 1, 0);
  const Tri t1{a, b, c}, t2{a, c, d};
  for (float s : {0.125f, 0.25f, 0.5f, 0.75f, 0.875f}) {
    for (const vec3& dir : {vec3(0, 0, -1), vec3(0.25f, 0.25f, -1), vec3(-0.5f, 0.5f, -1)}) {
      const vec3 o = vec3(s, s, 0) - 2.0f * dir;
      TriangleHit h1, h2;
      const bool hit1 = hits(o, dir, t1, &h1), hit2 = hits(o, dir, t2, &h2);
      EXPECT_NE(hit1, hit2) << s;
      EXPECT_FLOAT_EQ(hit1 ? h1.t : h2.t, 2.0f);
    }
  }
}

// A fan of triangles around one vertex (planar, or a shallow cone); rays aimed
// exactly at the shared vertex or at the shared spokes, from directions that
// see the fan as a disc around the vertex, hit at least one triangle.
TEST(TriangleIntersect, RayThroughFanVertexOrSpokesNeverMisses) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), ur(0.3f, 1.5f), ut(0.5f, 20.0f), us(0.05f, 0.95f);
  std::uniform_int_distribution<int> nk(3, 12);
  int tested = 0;
  for (int i = 0; i < 20000; ++i) {
    const vec3 v(u(rng), u(rng), u(rng));
    const vec3 axis = random_unit(rng);
    vec3 t, b;
    make_onb(axis, t, b);
    const int k = nk(rng);
    std::vector<vec3> ring(k);
    for (int j = 0; j < k; ++j) {
      // Angles increasing with jitter; every wedge well under π so the fan is a disc.
      const float ang = (float(j) + 0.4f * us(rng)) * 2.0f * kPi / float(k);
      const float cone = (i % 3 == 0) ? 0.0f : 0.4f * u(rng);
      ring[j] = v + ur(rng) * (std::cos(ang) * t + std::sin(ang) * b) + cone * axis;
    }
    std::vector<Tri> fan;
    for (int j = 0; j < k; ++j) fan.push_back(shuffled(v, ring[j], ring[(j + 1) % k], rng));
    // Directions within 60° of the axis (either side) see the fan as a disc.
    const vec3 d = random_unit(rng);
    if (std::abs(glm::dot(d, axis)) < 0.5f) continue;
    // Check in double that the projection along d winds once around v.
    dvec3 pt, pb;
    {
      vec3 ft, fb;
      make_onb(d, ft, fb);
      pt = dvec3(ft);
      pb = dvec3(fb);
    }
    double winding = 0.0;
    bool monotone = true;
    double first = 0.0;
    for (int j = 0; j < k; ++j) {
      const dvec3 r0 = dvec3(ring[j]) - dvec3(v), r1 = dvec3(ring[(j + 1) % k]) - dvec3(v);
      const double a0 = std::atan2(glm::dot(r0, pb), glm::dot(r0, pt));
      const double a1 = std::atan2(glm::dot(r1, pb), glm::dot(r1, pt));
      double da = a1 - a0;
      if (da > M_PI) da -= 2 * M_PI;
      if (da < -M_PI) da += 2 * M_PI;
      if (j == 0) first = da;
      if (da * first <= 0.0) monotone = false;
      winding += da;
    }
    if (!monotone || std::abs(std::abs(winding) - 2 * M_PI) > 1e-6) continue;
    const vec3 targets[] = {v, v + us(rng) * (ring[0] - v), v + us(rng) * (ring[k / 2] - v)};
    for (const vec3& target : targets) {
      const vec3 o = target - ut(rng) * d;
      int n = 0;
      for (const Tri& tri : fan) n += hits(o, d, tri);
      ASSERT_GE(n, 1) << "ray through a fan vertex/spoke missed every triangle, case " << i;
    }
    ++tested;
  }
  EXPECT_GT(tested, 5000);
}

// A closed octahedron in random poses: any ray from inside must leave through
// some face, including rays aimed exactly at its vertices and edges.
TEST(TriangleIntersect, RaysFromInsideAClosedMeshAlwaysHit) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), us(0.02f, 0.98f), sc(0.01f, 100.0f);
  const int faces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  const int edges[12][2] = {{0, 2}, {2, 1}, {1, 3}, {3, 0}, {0, 4}, {1, 4}, {2, 4}, {3, 4},
                            {0, 5}, {1, 5}, {2, 5}, {3, 5}};
  for (int i = 0; i < 3000; ++i) {
    const float s = sc(rng);
    mat4 m = glm::translate(mat4(1.0f), vec3(u(rng), u(rng), u(rng)) * 10.0f * s);
    m = glm::rotate(m, kPi * u(rng), random_unit(rng));
    m = glm::scale(m, vec3(s) * vec3(1.0f + 0.5f * us(rng), 1.0f + 0.5f * us(rng), 1.0f + 0.5f * us(rng)));
    const vec3 base[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    vec3 v[6];
    for (int j = 0; j < 6; ++j) v[j] = vec3(m * vec4(base[j], 1.0f));
    // Origin well inside: a random convex combination with the centre weighted.
    vec3 o = 0.5f * (v[0] + v[1]);
    for (int j = 0; j < 6; ++j) o += (0.4f / 6.0f) * us(rng) * (v[j] - o);
    auto count_hits = [&](const vec3& d) {
      int n = 0;
      for (const auto& f : faces) n += hits(o, d, Tri{v[f[0]], v[f[1]], v[f[2]]});
      return n;
    };
    for (int j = 0; j < 6; ++j) ASSERT_GE(count_hits(v[j] - o), 1) << "aimed at vertex " << j << ", case " << i;
    for (const auto& e : edges) {
      const vec3 target = v[e[0]] + us(rng) * (v[e[1]] - v[e[0]]);
      ASSERT_GE(count_hits(target - o), 1) << "aimed at an edge, case " << i;
    }
    for (int j = 0; j < 10; ++j) ASSERT_GE(count_hits(random_unit(rng)), 1) << "random direction, case " << i;
  }
}

TEST(TriangleIntersect, DegenerateTrianglesNeverHit) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), us(0.0f, 1.0f);
  for (int i = 0; i < 20000; ++i) {
    const vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    // Repeated vertices, a single point, and three points on the x axis:
    // exactly zero area in float.
    const Tri degenerate[] = {
        {a, a, b}, {a, b, b}, {b, a, a}, {a, a, a}, {vec3(a.x, 0, 0), vec3(b.x, 0, 0), vec3(0.5f * (a.x + b.x), 0, 0)}};
    for (const Tri& t : degenerate) {
      const vec3 target = t[0] + us(rng) * (t[1] - t[0]);
      const vec3 d = random_unit(rng);
      EXPECT_FALSE(hits(target - 3.0f * d, d, t)) << "degenerate triangle hit, case " << i;
      EXPECT_FALSE(hits(target - 3.0f * d, d, Tri{t[2], t[0], t[1]}));
    }
  }
}

TEST(TriangleIntersect, RayInThePlaneOfAnAxisAlignedTriangleDoesNotHit) {
  const Tri t{vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)};
  EXPECT_FALSE(hits(vec3(-1.0f, 0.25f, 0.0f), vec3(1, 0, 0), t));
  EXPECT_FALSE(hits(vec3(-1.0f, -1.0f, 0.0f), vec3(1, 1, 0), t));
}

// A ray leaving exactly from the surface (t = 0) is not a hit. Exact cases
// only: a vertex of any triangle, or a point of a triangle in a plane z = c.
// (Origins merely rounded onto the plane are the spawn offset's job.)
TEST(TriangleIntersect, OriginOnTheSurfaceIsNotAHit) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 5000; ++i) {
    const float s = std::ldexp(1.0f, int(u(rng) * 20));  // from 2^-20 to 2^20
    const Tri t{vec3(u(rng), u(rng), u(rng)) * s, vec3(u(rng), u(rng), u(rng)) * s, vec3(u(rng), u(rng), u(rng)) * s};
    for (int j = 0; j < 3; ++j) EXPECT_FALSE(hits(t[j], random_unit(rng), t)) << "self-hit from a vertex, case " << i;
    const float c = u(rng) * s;
    const Tri flat{vec3(-s, -s, c), vec3(s, -s, c), vec3(0.0f, s, c)};
    const vec3 o(0.5f * u(rng) * s * 0.5f, 0.25f * u(rng) * s, c);
    EXPECT_FALSE(hits(o, random_unit(rng), flat)) << "self-hit from inside a flat triangle, case " << i;
  }
}

TEST(TriangleIntersect, HitsOnlyBeforeTmax) {
  const Tri t{vec3(-1, -1, 0), vec3(1, -1, 0), vec3(0, 1, 0)};
  const vec3 o(0, 0, 1), d(0, 0, -1);
  EXPECT_TRUE(hits(o, d, t, nullptr, next_float_up(1.0f)));
  EXPECT_FALSE(hits(o, d, t, nullptr, 1.0f));
  EXPECT_FALSE(hits(o, d, t, nullptr, 0.5f));
  EXPECT_FALSE(hits(o, -d, t));  // behind
}

// No absolute epsilon: scaling the triangle and the ray origin by 2^k scales
// every intermediate exactly, so hit/miss and barycentrics are bit-identical
// and t scales exactly — for bunny-sized (1e-3) and huge triangles alike.
TEST(TriangleIntersect, InvariantUnderPowerOfTwoScaling) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int hits_seen = 0;
  for (int i = 0; i < 5000; ++i) {
    const Tri t{vec3(u(rng), u(rng), u(rng)), vec3(u(rng), u(rng), u(rng)), vec3(u(rng), u(rng), u(rng))};
    const vec3 o = vec3(u(rng), u(rng), u(rng)) * 3.0f;
    const vec3 d = glm::normalize(vec3(u(rng), u(rng), u(rng)) * 0.5f - o);
    TriangleHit h0;
    const bool r0 = hits(o, d, t, &h0);
    hits_seen += r0;
    for (int k : {-30, -10, -1, 1, 12, 40}) {
      const float s = std::ldexp(1.0f, k);
      TriangleHit h;
      const bool r = hits(o * s, d, Tri{t[0] * s, t[1] * s, t[2] * s}, &h);
      ASSERT_EQ(r, r0) << "hit/miss changed under scale 2^" << k << ", case " << i;
      if (r) {
        EXPECT_EQ(h.t, h0.t * s);
        EXPECT_EQ(h.b1, h0.b1);
        EXPECT_EQ(h.b2, h0.b2);
      }
    }
  }
  EXPECT_GT(hits_seen, 500);
}

// A tiny triangle (the bunny's edges are ~1e-3) far from the ray origin is
// still hit: an absolute determinant threshold would lose it. (Down to an
// edge of ~1e-5 of the distance: below that the conservative t bound, which
// grows as distance²/edge, exceeds t itself and the hit is rejected.)
TEST(TriangleIntersect, TinyTrianglesAreHit) {
  for (float e : {1e-2f, 1e-3f, 1e-4f}) {
    const Tri t{vec3(0, 0, 0), vec3(e, 0, 0), vec3(0, e, 0)};
    TriangleHit h;
    ASSERT_TRUE(hits(vec3(0.25f * e, 0.25f * e, 3.5f), vec3(0, 0, -1), t, &h)) << e;
    EXPECT_FLOAT_EQ(h.t, 3.5f);
    EXPECT_NEAR(h.b1, 0.25f, 1e-5f);
  }
}

}  // namespace
}  // namespace tessera
