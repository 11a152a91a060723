// The ray–box slab test: signed zeros in the direction, origins exactly on a
// slab plane, grazing rays, boxes behind the ray. The box is closed, so a ray
// that touches it must be reported (a BVH may visit too much, never too
// little), and a NaN from 0·inf must never be what decides.
#include "core/aabb.h"

#include <gtest/gtest.h>

#include <random>

namespace tessera {
namespace {

const vec3 kLo(-1.0f, -2.0f, 0.5f);
const vec3 kHi(3.0f, 1.0f, 4.0f);

bool slab(const vec3& o, const vec3& d, float tmin = 0.0f, float tmax = kInfinity, float* t_entry = nullptr) {
  const Ray r(o, d);
  float te = -1.0f;
  const bool hit = slab_test(kLo, kHi, r.origin(), r.inv_direction(), tmin, tmax, te);
  if (t_entry) *t_entry = te;
  return hit;
}

/// Exact answer in long double, with direction zeros handled by logic instead
/// of IEEE infinities: the reference the float test must never undercut.
bool reference_hit(const vec3& lo, const vec3& hi, const vec3& o, const vec3& d, float tmin, float tmax) {
  long double t0 = tmin, t1 = tmax;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0f) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    long double ta = ((long double)lo[a] - o[a]) / d[a];
    long double tb = ((long double)hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

TEST(RayInverseDirection, KeepsTheSignOfZero) {
  const Ray r(vec3(0.0f), vec3(-0.0f, 0.0f, 1.0f));
  EXPECT_EQ(r.inv_direction().x, -kInfinity);
  EXPECT_EQ(r.inv_direction().y, kInfinity);
  EXPECT_EQ(r.inv_direction().z, 1.0f);
}

TEST(SlabTest, ZeroDirectionComponentInsideSlabHitsForBothSigns) {
  for (float zero : {0.0f, -0.0f}) {
    float te;
    // Inside the x slab, moving only along z: x must not constrain anything.
    EXPECT_TRUE(slab(vec3(1.0f, 0.0f, -5.0f), vec3(zero, zero, 1.0f), 0.0f, kInfinity, &te)) << zero;
    EXPECT_FLOAT_EQ(te, 5.5f);
    EXPECT_TRUE(slab(vec3(1.0f, 0.0f, 10.0f), vec3(zero, zero, -1.0f), 0.0f, kInfinity, &te)) << zero;
    EXPECT_FLOAT_EQ(te, 6.0f);
  }
}

TEST(SlabTest, ZeroDirectionComponentOutsideSlabMissesForBothSigns) {
  for (float zero : {0.0f, -0.0f}) {
    EXPECT_FALSE(slab(vec3(-1.5f, 0.0f, -5.0f), vec3(zero, 0.0f, 1.0f))) << zero;  // below lo.x
    EXPECT_FALSE(slab(vec3(3.5f, 0.0f, -5.0f), vec3(zero, 0.0f, 1.0f))) << zero;   // above hi.x
    EXPECT_FALSE(slab(vec3(0.0f, 1.0f + 1e-6f, -5.0f), vec3(0.0f, zero, 1.0f))) << zero;
  }
}

// The NaN case: origin exactly on a slab plane with a ±0 direction component
// gives (plane − o)·(1/±0) = 0·±inf = NaN. The origin lies in the closed slab,
// so the ray must hit, for each plane and each sign of zero.
TEST(SlabTest, OriginOnSlabPlaneWithZeroDirectionHits) {
  for (int axis = 0; axis < 3; ++axis) {
    for (bool on_hi : {false, true}) {
      for (float zero : {0.0f, -0.0f}) {
        vec3 o = 0.5f * (kLo + kHi);
        o[axis] = on_hi ? kHi[axis] : kLo[axis];
        const int along = (axis + 1) % 3;
        o[along] = kLo[along] - 2.0f;  // outside along the travel axis, entering
        vec3 d(0.0f);
        d[axis] = zero;
        d[along] = 1.0f;
        float te;
        EXPECT_TRUE(slab(o, d, 0.0f, kInfinity, &te)) << "axis " << axis << " hi " << on_hi << " zero " << zero;
        EXPECT_FLOAT_EQ(te, 2.0f);
        // The same ray pointing away from the box misses: the NaN axis did
        // not force a hit, the travel axis decided.
        d[along] = -1.0f;
        EXPECT_FALSE(slab(o, d)) << "axis " << axis << " hi " << on_hi << " zero " << zero;
      }
    }
  }
}

// A signed-zero origin coordinate on a plane at ±0 makes (lo − o) itself a
// signed zero; every combination must still count as on the plane.
TEST(SlabTest, SignedZeroOriginOnSignedZeroPlane) {
  for (float plane : {0.0f, -0.0f}) {
    for (float ox : {0.0f, -0.0f}) {
      for (float dx : {0.0f, -0.0f}) {
        const vec3 lo(plane, -1.0f, -1.0f), hi(1.0f, 1.0f, 1.0f);
        const Ray r(vec3(ox, 0.0f, -3.0f), vec3(dx, 0.0f, 1.0f));
        float te;
        EXPECT_TRUE(slab_test(lo, hi, r.origin(), r.inv_direction(), 0.0f, kInfinity, te))
            << plane << " " << ox << " " << dx;
        const vec3 lo2(-1.0f, -1.0f, -1.0f), hi2(plane, 1.0f, 1.0f);
        EXPECT_TRUE(slab_test(lo2, hi2, r.origin(), r.inv_direction(), 0.0f, kInfinity, te))
            << plane << " " << ox << " " << dx;
      }
    }
  }
}

TEST(SlabTest, OriginOnPlaneMovingAcrossIt) {
  float te;
  // On lo.x moving +x (into the box) and −x (away): entry 0, then a miss.
  EXPECT_TRUE(slab(vec3(kLo.x, 0.0f, 1.0f), vec3(1.0f, 0.0f, 0.0f), 0.0f, kInfinity, &te));
  EXPECT_EQ(te, 0.0f);
  // Leaving from the lo face: the exit distance is 0, still a touch of the closed box.
  EXPECT_TRUE(slab(vec3(kLo.x, 0.0f, 1.0f), vec3(-1.0f, 0.0f, 0.0f)));
  EXPECT_FALSE(slab(vec3(kLo.x - 1e-3f, 0.0f, 1.0f), vec3(-1.0f, 0.0f, 0.0f)));
  EXPECT_TRUE(slab(vec3(kHi.x, 0.0f, 1.0f), vec3(-1.0f, 0.0f, 0.0f), 0.0f, kInfinity, &te));
  EXPECT_EQ(te, 0.0f);
}

TEST(SlabTest, RaysGrazingFacesAndEdgesHit) {
  float te;
  // Along the top face (y = hi.y), parallel to it.
  EXPECT_TRUE(slab(vec3(-5.0f, kHi.y, 1.0f), vec3(1.0f, 0.0f, 0.0f)));
  // Along an edge (y = hi.y, z = lo.z).
  EXPECT_TRUE(slab(vec3(-5.0f, kHi.y, kLo.z), vec3(1.0f, 0.0f, 0.0f)));
  // Diagonal through a single edge point: (lo.x, hi.y) at t = 1; exact in float.
  EXPECT_TRUE(slab(vec3(kLo.x - 1.0f, kHi.y - 1.0f, 1.0f), vec3(1.0f, 1.0f, 0.0f), 0.0f, kInfinity, &te));
  EXPECT_FLOAT_EQ(te, 1.0f);
  // Diagonal through a single corner, from outside.
  EXPECT_TRUE(slab(kHi + vec3(0.5f, 0.5f, 0.5f), vec3(-1.0f), 0.0f, kInfinity, &te));
  EXPECT_FLOAT_EQ(te, 0.5f);
  // Just past the edge: a clear miss.
  EXPECT_FALSE(slab(vec3(kLo.x - 1.0f, kHi.y - 1.0f + 1e-3f, 1.0f), vec3(1.0f, 1.0f, 0.0f)));
}

// Randomised: lines built to pass exactly through a point of an edge or a
// corner (dyadic coordinates, directions of ten significant bits and
// power-of-two t, so the origin is exact). Only the rounding of 1/d remains, and the far-distance
// scale must absorb it: every such ray hits.
TEST(SlabTest, RandomRaysThroughEdgesAndCornersAlwaysHit) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> coord(-64, 64), dir(-1023, 1023), pick(0, 1), texp(-9, -3);
  int tested = 0;
  for (int iter = 0; iter < 200000; ++iter) {
    vec3 lo(coord(rng) / 8.0f, coord(rng) / 8.0f, coord(rng) / 8.0f);
    const vec3 hi = lo + vec3((1 + std::abs(coord(rng))) / 8.0f, (1 + std::abs(coord(rng))) / 8.0f,
                              (1 + std::abs(coord(rng))) / 8.0f);
    // Target on an edge: two coordinates on planes, the third inside (or a corner).
    vec3 target;
    const int free_axis = iter % 4;  // 3 = corner
    for (int a = 0; a < 3; ++a) target[a] = pick(rng) ? hi[a] : lo[a];
    if (free_axis < 3) target[free_axis] = 0.5f * (lo[free_axis] + hi[free_axis]);
    const vec3 d(float(dir(rng)), float(dir(rng)), float(dir(rng)));
    if (d == vec3(0.0f)) continue;
    const float t = std::ldexp(1.0f, texp(rng));
    const vec3 o = target - t * d;  // exact: dyadic values of few bits
    for (int a = 0; a < 3; ++a) ASSERT_EQ(double(o[a]) + double(t) * double(d[a]), double(target[a]));
    const Ray r(o, d);
    float te;
    ++tested;
    ASSERT_TRUE(slab_test(lo, hi, r.origin(), r.inv_direction(), 0.0f, kInfinity, te))
        << "lo " << lo.x << "," << lo.y << "," << lo.z << " hi " << hi.x << "," << hi.y << "," << hi.z << " o " << o.x
        << "," << o.y << "," << o.z << " d " << d.x << "," << d.y << "," << d.z;
    EXPECT_LE(te, t * (1.0f + 1e-5f));
  }
  EXPECT_GT(tested, 150000);
}

// Randomised against the exact reference, with origins on a coarse grid (so
// they often lie on a slab plane) and directions with many ±0 components.
TEST(SlabTest, NeverMissesWhatTheExactTestHits) {
  std::mt19937 rng(777);
  std::uniform_int_distribution<int> g(-4, 4), z(0, 3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int hits = 0, nan_cases = 0;
  for (int iter = 0; iter < 300000; ++iter) {
    vec3 lo(float(g(rng)), float(g(rng)), float(g(rng)));
    vec3 hi(float(g(rng)), float(g(rng)), float(g(rng)));
    for (int a = 0; a < 3; ++a)
      if (lo[a] > hi[a]) std::swap(lo[a], hi[a]);
    const vec3 o(float(g(rng)), float(g(rng)), float(g(rng)));
    vec3 d;
    for (int a = 0; a < 3; ++a) {
      const int k = z(rng);
      d[a] = k == 0 ? 0.0f : k == 1 ? -0.0f : u(rng);
    }
    if (d == vec3(0.0f)) continue;
    const Ray r(o, d);
    for (int a = 0; a < 3; ++a) nan_cases += d[a] == 0.0f && (o[a] == lo[a] || o[a] == hi[a]);
    float te;
    const bool got = slab_test(lo, hi, r.origin(), r.inv_direction(), 0.0f, kInfinity, te);
    const bool want = reference_hit(lo, hi, o, d, 0.0f, kInfinity);
    hits += want;
    if (want) {
      ASSERT_TRUE(got) << "missed: lo " << lo.x << "," << lo.y << "," << lo.z << " hi " << hi.x << "," << hi.y << ","
                       << hi.z << " o " << o.x << "," << o.y << "," << o.z << " d " << d.x << "," << d.y << "," << d.z;
      EXPECT_GE(te, 0.0f);
    } else {
      // Grid coordinates and these directions leave no near misses the
      // conservative scale could turn into a hit, except through a zero axis,
      // which the exact test decides identically.
      bool parallel_outside = false;
      for (int a = 0; a < 3; ++a) parallel_outside |= d[a] == 0.0f && (o[a] < lo[a] || o[a] > hi[a]);
      if (parallel_outside) { EXPECT_FALSE(got) << "parallel ray outside a slab reported a hit"; }
    }
  }
  EXPECT_GT(hits, 10000);
  EXPECT_GT(nan_cases, 10000);  // the 0·inf case really was exercised
}

TEST(SlabTest, BoxBehindTheRayMisses) {
  EXPECT_FALSE(slab(vec3(1.0f, 0.0f, 10.0f), vec3(0.0f, 0.0f, 1.0f)));
  EXPECT_FALSE(slab(vec3(1.0f, 0.0f, -10.0f), vec3(0.0f, -0.0f, -1.0f)));
  EXPECT_FALSE(slab(vec3(10.0f, 10.0f, 10.0f), vec3(1.0f, 1.0f, 1.0f)));
  // Behind even with the origin on a plane and a zero component.
  EXPECT_FALSE(slab(vec3(kLo.x, 0.0f, 10.0f), vec3(0.0f, 0.0f, 1.0f)));
  EXPECT_FALSE(slab(vec3(kLo.x, 0.0f, 10.0f), vec3(-0.0f, 0.0f, 1.0f)));
}

TEST(SlabTest, OriginInsideHitsWithEntryAtTmin) {
  float te;
  EXPECT_TRUE(slab(vec3(1.0f, 0.0f, 1.0f), vec3(0.3f, -0.2f, 0.9f), 0.0f, kInfinity, &te));
  EXPECT_EQ(te, 0.0f);
  EXPECT_TRUE(slab(vec3(1.0f, 0.0f, 1.0f), vec3(0.0f, -0.0f, 1.0f), 0.25f, kInfinity, &te));
  EXPECT_EQ(te, 0.25f);
}

TEST(SlabTest, RespectsTheTInterval) {
  // Box entered at t = 5.5 (z from −5 to lo.z = 0.5) and left at 9.
  const vec3 o(1.0f, 0.0f, -5.0f), d(0.0f, 0.0f, 1.0f);
  EXPECT_TRUE(slab(o, d, 0.0f, 6.0f));
  EXPECT_FALSE(slab(o, d, 0.0f, 5.0f));   // stops before the box
  EXPECT_FALSE(slab(o, d, 9.5f, 20.0f));  // starts after it
  EXPECT_TRUE(slab(o, d, 8.5f, 20.0f));
}

TEST(SlabTest, FlatBoxOfAnAxisAlignedTriangle) {
  // A box with lo.y == hi.y (the bounds of a triangle in the plane y = 0).
  const vec3 lo(-1.0f, 0.0f, -1.0f), hi(1.0f, 0.0f, 1.0f);
  for (float zero : {0.0f, -0.0f}) {
    const Ray in_plane(vec3(-3.0f, 0.0f, 0.0f), vec3(1.0f, zero, 0.0f));
    float te;
    EXPECT_TRUE(slab_test(lo, hi, in_plane.origin(), in_plane.inv_direction(), 0.0f, kInfinity, te));
    const Ray above(vec3(-3.0f, 1e-7f, 0.0f), vec3(1.0f, zero, 0.0f));
    EXPECT_FALSE(slab_test(lo, hi, above.origin(), above.inv_direction(), 0.0f, kInfinity, te));
  }
  const Ray down(vec3(0.25f, 2.0f, 0.5f), vec3(0.0f, -1.0f, 0.0f));
  float te;
  EXPECT_TRUE(slab_test(lo, hi, down.origin(), down.inv_direction(), 0.0f, kInfinity, te));
  EXPECT_FLOAT_EQ(te, 2.0f);
}

}  // namespace
}  // namespace tessera
