// The mesh BVH (BLAS) against brute force over every triangle: same hit/miss
// and the same closest t for random rays on random soups (1 and 2 triangles
// up to thousands) and on the bunny; any-hit agrees with closest-hit; the
// tree is a valid BVH; degenerate inputs (many identical triangles, nested or
// exponentially spaced ones) keep the depth under the fixed traversal stack.
#include "accel/blas.h"
#include "accel/bvh_builder.h"
#include "io/gltf_loader.h"
#include "support/random_unit.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <random>

namespace tessera {
namespace {

struct BruteHit {
  bool found = false;
  float t = kInfinity;
  uint32_t prim = 0;
};

/// Brute force over every triangle, in index order, with the same triangle
/// test the BLAS uses. Each triangle is first checked against its bounding
/// sphere (in a vectorisable loop, generously inflated so it can only keep
/// too many): independent of any BVH code, and fast enough for the bunny.
class BruteForce {
 public:
  explicit BruteForce(const Mesh& m) : m_(m) {
    for (const uvec3& t : m.triangles) {
      const dvec3 p0(m.positions[t.x]), p1(m.positions[t.y]), p2(m.positions[t.z]);
      const dvec3 c = (p0 + p1 + p2) / 3.0;
      const double r = std::max({glm::length(p0 - c), glm::length(p1 - c), glm::length(p2 - c)});
      cx_.push_back(float(c.x));
      cy_.push_back(float(c.y));
      cz_.push_back(float(c.z));
      const float ri = float(r * (1.0 + 1e-3) + 1e-5 * glm::length(c) + 1e-30);
      r_.push_back(ri);
      r2_.push_back(ri * ri);
    }
  }

  /// `use_cull` false tests every triangle (to check the cull itself).
  [[nodiscard]] BruteHit closest(const vec3& o, const vec3& d, bool use_cull = true) const {
    const size_t n = cx_.size();
    std::vector<int32_t> keep(n, 1);
    if (use_cull) cull(n, cx_.data(), cy_.data(), cz_.data(), r_.data(), r2_.data(), o, glm::normalize(d), keep.data());
    const WatertightRay wr(o, d);
    BruteHit b;
    for (uint32_t i = 0; i < n; ++i) {
      if (!keep[i]) continue;
      const uvec3 t = m_.triangles[i];
      TriangleHit h;
      if (intersect_triangle(wr, m_.positions[t.x], m_.positions[t.y], m_.positions[t.z], b.t, h)) {
        b.found = true;
        b.t = h.t;
        b.prim = i;
      }
    }
    return b;
  }

 private:
  /// Squared distance of each centre to the ray's line, |oc × dn|², against
  /// the radius (plus a relative slack for the rounding of far centres), and
  /// not entirely behind the origin. Plain arrays so it vectorises.
  static void cull(size_t n, const float* __restrict cx, const float* __restrict cy, const float* __restrict cz,
                   const float* __restrict r, const float* __restrict r2, vec3 o, vec3 dn, int32_t* __restrict keep) {
    const float dx = dn.x, dy = dn.y, dz = dn.z, px = o.x, py = o.y, pz = o.z;
    for (size_t i = 0; i < n; ++i) {
      const float ox = cx[i] - px, oy = cy[i] - py, oz = cz[i] - pz;
      const float ax = oy * dz - oz * dy, ay = oz * dx - ox * dz, az = ox * dy - oy * dx;
      const float d2 = ax * ax + ay * ay + az * az;
      const float len2 = ox * ox + oy * oy + oz * oz;
      const float along = ox * dx + oy * dy + oz * dz;
      keep[i] = (d2 <= r2[i] + 1e-5f * len2) & (along >= -r[i]);
    }
  }

  const Mesh& m_;
  std::vector<float> cx_, cy_, cz_, r_, r2_;
};

using test::random_unit;

struct TestRay {
  vec3 o, d;
};

/// A mix of rays: random origins and directions; rays aimed at interior
/// points, vertices and edge points of random triangles; rays starting on a
/// triangle; and axis-aligned directions with ±0 components (the slab
/// test's NaN path).
std::vector<TestRay> make_rays(const Mesh& m, size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  const AABB b = m.bounds();
  const vec3 c = b.center();
  const float r = 0.75f * glm::length(b.extent()) + 1e-6f;
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), u01(0.0f, 1.0f);
  std::uniform_int_distribution<uint32_t> tri(0, uint32_t(m.triangles.size() - 1));
  std::uniform_int_distribution<int> kind(0, 5), axis(0, 2), sign(0, 3);
  std::vector<TestRay> rays(n);
  for (TestRay& ray : rays) {
    const vec3 o = c + r * vec3(u(rng), u(rng), u(rng));
    const uvec3 t = m.triangles[tri(rng)];
    const vec3 p0 = m.positions[t.x], p1 = m.positions[t.y], p2 = m.positions[t.z];
    float b1 = u01(rng), b2 = u01(rng);
    if (b1 + b2 > 1.0f) b1 = 1.0f - b1, b2 = 1.0f - b2;
    switch (kind(rng)) {
      case 0: ray = {o, random_unit(rng)}; break;
      case 1: ray = {o, (1.0f - b1 - b2) * p0 + b1 * p1 + b2 * p2 - o}; break;  // interior point
      case 2: ray = {o, p0 - o}; break;                                         // a vertex
      case 3: ray = {o, p1 + b1 * (p2 - p1) - o}; break;                        // an edge point
      case 4: ray = {(1.0f - b1 - b2) * p0 + b1 * p1 + b2 * p2, random_unit(rng)}; break;  // leaving a surface
      default: {
        const int k = sign(rng);
        vec3 d(k & 1 ? -0.0f : 0.0f, k & 2 ? -0.0f : 0.0f, k & 1 ? 0.0f : -0.0f);
        d[axis(rng)] = u(rng) < 0.0f ? -1.0f : 1.0f;
        // Origins on vertex coordinates put them exactly on slab planes.
        vec3 oo = o;
        oo[(axis(rng) + 1) % 3] = p0[(axis(rng) + 1) % 3];
        ray = {oo, d};
        break;
      }
    }
    if (ray.d == vec3(0.0f)) ray.d = vec3(0.0f, 0.0f, 1.0f);
  }
  return rays;
}

/// Compares the BLAS with brute force over `rays`, in parallel on the test
/// machine's cores; returns the number of hits.
size_t expect_matches_brute_force(const Mesh& m, const std::vector<TestRay>& rays, const char* what) {
  const Blas blas(m);
  const BruteForce brute(m);
  std::atomic<size_t> hits{0}, mismatches{0}, any_mismatches{0};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 256), [&](const tbb::blocked_range<size_t>& range) {
    TraceCounters c;
    for (size_t i = range.begin(); i != range.end(); ++i) {
      const Ray ray(rays[i].o, rays[i].d);
      const BruteHit want = brute.closest(ray.origin(), ray.direction());
      float tmax = kInfinity;
      SurfaceHit got;
      const bool found = blas.intersect(ray.origin(), ray.direction(), ray.inv_direction(), tmax, got, c);
      bool ok = found == want.found;
      if (ok && found) {
        // The same triangle test on the same vertices: t agrees up to the
        // order in which candidates shrank tmax (equal in practice). The
        // triangle may differ only in a tie (a shared edge or vertex), which
        // the t check covers.
        ok = std::abs(got.t - want.t) <= 1e-6f * want.t && tmax == got.t;
      }
      if (!ok && mismatches.fetch_add(1) < 5) {
        ADD_FAILURE() << what << ": ray " << i << " o (" << ray.origin().x << ", " << ray.origin().y << ", "
                      << ray.origin().z << ") d (" << ray.direction().x << ", " << ray.direction().y << ", "
                      << ray.direction().z << "): brute force " << want.found << " t " << want.t << " prim "
                      << want.prim << ", BLAS " << found << " t " << got.t << " prim " << got.prim;
      }
      // Any-hit: occluded within tmax exactly when the closest hit is nearer.
      bool any_ok = blas.occluded(ray.origin(), ray.direction(), ray.inv_direction(), kInfinity, c) == want.found;
      if (want.found) {
        any_ok &= blas.occluded(ray.origin(), ray.direction(), ray.inv_direction(), want.t * (1.0f + 1e-5f), c);
        any_ok &= !blas.occluded(ray.origin(), ray.direction(), ray.inv_direction(), want.t * (1.0f - 1e-5f), c);
      }
      if (!any_ok && any_mismatches.fetch_add(1) < 5)
        ADD_FAILURE() << what << ": any-hit disagrees with closest hit for ray " << i << " (closest "
                      << want.found << " t " << want.t << ")";
      hits += want.found;
    }
  });
  EXPECT_EQ(mismatches.load(), 0u) << what;
  EXPECT_EQ(any_mismatches.load(), 0u) << what;
  return hits.load();
}

/// Structural invariants: every primitive in exactly one leaf, children
/// inside their parent, each leaf's box holding its triangles, depth bound.
void expect_valid_bvh(const Bvh& bvh, const std::vector<AABB>& prim_boxes) {
  ASSERT_FALSE(bvh.empty());
  ASSERT_EQ(bvh.prim_order.size(), prim_boxes.size());
  EXPECT_LT(bvh.max_depth, uint32_t(kBvhStackSize));
  std::vector<int> seen_prim(prim_boxes.size(), 0), seen_node(bvh.nodes.size(), 0);
  auto inside = [](const vec3& lo, const vec3& hi, const AABB& b) {
    return glm::all(glm::lessThanEqual(lo, b.lo)) && glm::all(glm::lessThanEqual(b.hi, hi));
  };
  struct Item {
    uint32_t node, depth;
  };
  std::vector<Item> stack{{0, 1}};
  uint32_t max_depth = 0;
  size_t leaves = 0;
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    ASSERT_LT(it.node, bvh.nodes.size());
    ASSERT_EQ(seen_node[it.node]++, 0) << "node reached twice";
    max_depth = std::max(max_depth, it.depth);
    const BvhNode& n = bvh.nodes[it.node];
    if (n.is_leaf()) {
      ++leaves;
      ASSERT_GT(n.count(), 0u);
      ASSERT_LE(size_t(n.first()) + n.count(), bvh.prim_order.size());
      for (uint32_t i = n.first(); i < n.first() + n.count(); ++i) {
        const uint32_t p = bvh.prim_order[i];
        ASSERT_LT(p, prim_boxes.size());
        seen_prim[p]++;
        EXPECT_TRUE(inside(n.lo, n.hi, prim_boxes[p])) << "leaf box misses its primitive " << p;
      }
    } else {
      for (uint32_t c : {n.left(), n.right()}) {
        ASSERT_LT(c, bvh.nodes.size());
        AABB cb;
        cb.lo = bvh.nodes[c].lo;
        cb.hi = bvh.nodes[c].hi;
        EXPECT_TRUE(inside(n.lo, n.hi, cb)) << "child outside its parent";
        stack.push_back({c, it.depth + 1});
      }
    }
  }
  for (size_t p = 0; p < seen_prim.size(); ++p) ASSERT_EQ(seen_prim[p], 1) << "primitive " << p;
  EXPECT_EQ(bvh.nodes.size(), 2 * leaves - 1) << "unreachable nodes";
  EXPECT_EQ(max_depth, bvh.max_depth);
}

std::vector<AABB> triangle_boxes(const Mesh& m) {
  std::vector<AABB> boxes;
  for (const uvec3& t : m.triangles) {
    AABB b;
    b.extend(m.positions[t.x]);
    b.extend(m.positions[t.y]);
    b.extend(m.positions[t.z]);
    boxes.push_back(b);
  }
  return boxes;
}

Mesh random_soup(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), us(0.0f, 1.0f);
  Mesh m;
  for (size_t i = 0; i < n; ++i) {
    // Sizes from 1e-3 to 1 of the soup's extent.
    const float size = std::pow(10.0f, -3.0f * us(rng));
    const vec3 c(u(rng), u(rng), u(rng));
    const uint32_t base = uint32_t(m.positions.size());
    for (int k = 0; k < 3; ++k) m.positions.push_back(c + size * vec3(u(rng), u(rng), u(rng)));
    m.triangles.emplace_back(base, base + 1, base + 2);
    m.triangle_material.push_back(0);
  }
  return m;
}

// The sphere cull of the brute force must never drop the closest hit.
TEST(BruteForceReference, SphereCullKeepsTheClosestHit) {
  const Mesh m = random_soup(500, 3);
  const BruteForce brute(m);
  size_t hits = 0;
  for (const TestRay& r : make_rays(m, 20000, 4)) {
    const BruteHit a = brute.closest(r.o, r.d, true), b = brute.closest(r.o, r.d, false);
    ASSERT_EQ(a.found, b.found);
    ASSERT_EQ(a.t, b.t);
    hits += a.found;
  }
  EXPECT_GT(hits, 5000u);
}

class BvhSoupTest : public ::testing::TestWithParam<size_t> {};

TEST_P(BvhSoupTest, ClosestHitEqualsBruteForce) {
  const size_t n = GetParam();
  const Mesh m = random_soup(n, uint32_t(n) * 7919u);
  expect_valid_bvh(Blas(m).bvh(), triangle_boxes(m));
  const size_t hits = expect_matches_brute_force(m, make_rays(m, 100000, uint32_t(n)), "soup");
  EXPECT_GT(hits, 20000u);  // the rays really exercise hits, not only misses
}

INSTANTIATE_TEST_SUITE_P(Sizes, BvhSoupTest, ::testing::Values(1, 2, 3, 9, 100, 2000),
                         [](const auto& info) { return std::to_string(info.param) + "_triangles"; });

// The bunny: 69,451 triangles sharing vertices and edges, edges ~1e-3 of its
// size; 100k rays (7e9 triangle–ray pairs for the brute force, most culled
// by the vectorised sphere test).
TEST(BvhBunny, ClosestHitEqualsBruteForce) {
  const Scene s = load_gltf_file(test::source_path("scenes/cornell-bunny.gltf"));
  const Mesh* bunny = nullptr;
  for (const Mesh& m : s.meshes)
    if (!bunny || m.triangle_count() > bunny->triangle_count()) bunny = &m;
  ASSERT_NE(bunny, nullptr);
  ASSERT_GT(bunny->triangle_count(), 60000u);
  expect_valid_bvh(Blas(*bunny).bvh(), triangle_boxes(*bunny));
  const size_t hits = expect_matches_brute_force(*bunny, make_rays(*bunny, 100000, 99), "bunny");
  EXPECT_GT(hits, 25000u);
}

Mesh copies_of(const std::vector<vec3>& tri, size_t n) {
  Mesh m;
  for (size_t i = 0; i < n; ++i) {
    const uint32_t base = uint32_t(m.positions.size());
    for (const vec3& p : tri) m.positions.push_back(p);
    m.triangles.emplace_back(base, base + 1, base + 2);
    m.triangle_material.push_back(0);
  }
  return m;
}

TEST(BvhDegenerate, ManyIdenticalTriangles) {
  const Mesh m = copies_of({vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)}, 20000);
  const Blas blas(m);
  expect_valid_bvh(blas.bvh(), triangle_boxes(m));
  expect_matches_brute_force(m, make_rays(m, 2000, 5), "identical");
}

TEST(BvhDegenerate, NestedTrianglesWithOneCentroid) {
  Mesh m;
  for (int i = 0; i < 5000; ++i) {
    const float s = std::pow(1.002f, float(i));
    const uint32_t base = uint32_t(m.positions.size());
    m.positions.push_back(s * vec3(-1, -1, 0));
    m.positions.push_back(s * vec3(2, -1, 0));
    m.positions.push_back(s * vec3(-1, 2, 0));
    m.triangles.emplace_back(base, base + 1, base + 2);
    m.triangle_material.push_back(0);
  }
  expect_valid_bvh(Blas(m).bvh(), triangle_boxes(m));
  expect_matches_brute_force(m, make_rays(m, 2000, 6), "nested");
}

// Centroids at 1.05^i: each SAH split peels off a few primitives, the worst
// case for tree depth, which the builder must cap below the stack size.
TEST(BvhDegenerate, ExponentiallySpacedTriangles) {
  Mesh m;
  for (int i = 0; i < 1500; ++i) {
    const float x = std::pow(1.05f, float(i)) * 1e-20f;
    const float w = 0.01f * x;
    const uint32_t base = uint32_t(m.positions.size());
    m.positions.push_back(vec3(x, 0, 0));
    m.positions.push_back(vec3(x + w, 0, 0));
    m.positions.push_back(vec3(x, w, w));
    m.triangles.emplace_back(base, base + 1, base + 2);
    m.triangle_material.push_back(0);
  }
  const Blas blas(m);
  expect_valid_bvh(blas.bvh(), triangle_boxes(m));
  EXPECT_GT(blas.bvh().max_depth, uint32_t(kBvhStackSize / 2));  // reached the builder's median fallback
  EXPECT_LT(blas.bvh().max_depth, uint32_t(kBvhStackSize));
  expect_matches_brute_force(m, make_rays(m, 2000, 7), "exponential");
}

TEST(BvhDegenerate, SingleTriangleAndEmptyMesh) {
  const Mesh one = copies_of({vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)}, 1);
  const Blas blas(one);
  ASSERT_EQ(blas.bvh().nodes.size(), 1u);
  EXPECT_TRUE(blas.bvh().nodes[0].is_leaf());
  const Mesh none;
  const Blas empty(none);
  float tmax = kInfinity;
  SurfaceHit h;
  TraceCounters c;
  const Ray r(vec3(0.25f, 0.25f, 1.0f), vec3(0, 0, -1));
  EXPECT_FALSE(empty.intersect(r.origin(), r.direction(), r.inv_direction(), tmax, h, c));
  EXPECT_FALSE(empty.occluded(r.origin(), r.direction(), r.inv_direction(), kInfinity, c));
  EXPECT_TRUE(blas.intersect(r.origin(), r.direction(), r.inv_direction(), tmax, h, c));
  EXPECT_FLOAT_EQ(tmax, 1.0f);
}

// build_bvh on boxes alone (the TLAS path): all boxes identical, and many
// boxes of zero extent at one point.
TEST(BvhDegenerate, BuilderOnIdenticalAndPointBoxes) {
  std::vector<AABB> boxes(100000);
  for (AABB& b : boxes) {
    b.lo = vec3(0.0f);
    b.hi = vec3(1.0f);
  }
  expect_valid_bvh(build_bvh(boxes), boxes);
  for (AABB& b : boxes) b.lo = b.hi = vec3(3.0f);
  BvhBuildOptions opt;
  opt.max_leaf_size = 2;
  expect_valid_bvh(build_bvh(boxes, opt), boxes);
}

}  // namespace
}  // namespace tessera
