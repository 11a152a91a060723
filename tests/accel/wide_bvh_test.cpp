// Every traversal path against the brute-force reference: the binary BVH
// and the 4- and 8-wide BVHs, each with every ISA compiled in (the scalar
// lanes included), on 100k random rays — closest hits bit for bit, any-hit
// agreement — and a watertightness check on rays aimed at shared edges.
#include "accel/blas.h"
#include "io/gltf_loader.h"
#include "core/pcg32.h"
#include "support/test_scenes.h"
#include "accel/wide_blas.h"

#include <gtest/gtest.h>

#include <bit>

namespace tessera {
namespace {

struct TestRay {
  vec3 o, d;
};

struct RefHit {
  bool hit = false;
  float t = kInfinity;
  uint32_t prim = 0;
  float b1 = 0, b2 = 0;
};

float uniform(Pcg32& r) { return r.next_float(); }
vec3 uniform3(Pcg32& r) { return vec3(uniform(r), uniform(r), uniform(r)); }

/// Part of the bunny (shared vertices, real proportions) plus a random soup
/// of large, small and sliver triangles around it.
Mesh test_mesh() {
  const Scene s = load_gltf_file(test::source_path("scenes/cornell-bunny.gltf"));
  const Mesh* bunny = &s.meshes[0];
  for (const Mesh& m : s.meshes)
    if (m.triangle_count() > bunny->triangle_count()) bunny = &m;
  Mesh m;
  m.positions = bunny->positions;
  m.triangles.assign(bunny->triangles.begin(), bunny->triangles.begin() + 1000);
  const AABB b = bunny->bounds();
  Pcg32 rng(42, 7);
  for (int i = 0; i < 300; ++i) {
    const vec3 c = b.lo + (b.hi - b.lo) * uniform3(rng);
    const float size = (i % 5 == 0 ? 0.5f : 0.05f) * max_component(b.hi - b.lo);
    const vec3 p0 = c + size * (uniform3(rng) - 0.5f);
    const vec3 p1 = c + size * (uniform3(rng) - 0.5f);
    // Every fourth is a sliver: the third vertex nearly on the first edge.
    const vec3 p2 = i % 4 == 0 ? glm::mix(p0, p1, uniform(rng)) + 1e-4f * size * uniform3(rng)
                               : c + size * (uniform3(rng) - 0.5f);
    const uint32_t k = uint32_t(m.positions.size());
    m.positions.insert(m.positions.end(), {p0, p1, p2});
    m.triangles.push_back(uvec3(k, k + 1, k + 2));
  }
  m.triangle_material.assign(m.triangles.size(), 0);
  return m;
}

/// Half the rays start anywhere near the mesh in any direction (mostly
/// misses), half aim at a random point of a random triangle.
std::vector<TestRay> test_rays(const Mesh& m, size_t n) {
  const AABB b = m.bounds();
  const vec3 ext = b.hi - b.lo;
  Pcg32 rng(1234, 5);
  std::vector<TestRay> rays(n);
  for (size_t i = 0; i < n; ++i) {
    const vec3 o = b.lo - 0.5f * ext + 2.0f * ext * uniform3(rng);
    vec3 d;
    if (i % 2 == 0) {
      d = uniform3(rng) - 0.5f;
    } else {
      const uvec3 t = m.triangles[std::min<size_t>(size_t(uniform(rng) * float(m.triangles.size())), m.triangles.size() - 1)];
      float u = uniform(rng), v = uniform(rng);
      if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;
      d = m.positions[t.x] + u * (m.positions[t.y] - m.positions[t.x]) + v * (m.positions[t.z] - m.positions[t.x]) - o;
    }
    if (i % 7 == 3) d.x = 0.0f;  // axis-parallel components: 1/d = ±inf
    if (glm::dot(d, d) == 0.0f) d = vec3(0, 0, 1);
    rays[i] = {o, d};
  }
  return rays;
}

RefHit brute_force(const Mesh& m, const TestRay& r) {
  const WatertightRay wr(r.o, r.d);
  RefHit best;
  for (uint32_t i = 0; i < m.triangles.size(); ++i) {
    const uvec3 t = m.triangles[i];
    TriangleHit th;
    if (intersect_triangle(wr, m.positions[t.x], m.positions[t.y], m.positions[t.z], best.t, th))
      best = {true, th.t, i, th.b1, th.b2};
  }
  return best;
}

vec3 inverse(const vec3& d) { return vec3(1.0f / d.x, 1.0f / d.y, 1.0f / d.z); }

const Mesh& mesh() {
  static const Mesh m = test_mesh();
  return m;
}

/// 100k rays and their brute-force answers, computed once per process (the
/// brute force is the expensive part, so all layouts share one test).
struct Fixture {
  std::vector<TestRay> rays = test_rays(mesh(), 100000);
  std::vector<RefHit> ref;
  Fixture() {
    ref.reserve(rays.size());
    for (const TestRay& r : rays) ref.push_back(brute_force(mesh(), r));
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

/// Runs `closest(o, d, inv_d, tmax, hit)` and `any(o, d, inv_d, tmax)` of one
/// structure on the fixture and compares with the reference.
template <class Closest, class Any>
void check_against_brute_force(const char* what, Closest&& closest, Any&& any) {
  const Fixture& f = fixture();
  size_t hits = 0, ties = 0;
  for (size_t i = 0; i < f.rays.size(); ++i) {
    const TestRay& r = f.rays[i];
    const RefHit& ref = f.ref[i];
    const vec3 inv_d = inverse(r.d);
    float tmax = kInfinity;
    SurfaceHit h;
    TraceCounters c;
    const bool hit = closest(r.o, r.d, inv_d, tmax, h, c);
    ASSERT_EQ(hit, ref.hit) << what << ": ray " << i;
    if (hit) {
      ++hits;
      ASSERT_EQ(std::bit_cast<uint32_t>(h.t), std::bit_cast<uint32_t>(ref.t)) << what << ": ray " << i;
      if (h.prim == ref.prim) {
        ASSERT_EQ(h.b1, ref.b1) << what << ": ray " << i;
        ASSERT_EQ(h.b2, ref.b2) << what << ": ray " << i;
      } else {
        ++ties;  // another triangle at exactly the same t (a shared edge or vertex)
      }
    }
    // Any-hit: short of the closest hit nothing, beyond it something.
    const float t_short = ref.hit ? 0.5f * ref.t : kInfinity;
    ASSERT_FALSE(ref.hit && any(r.o, r.d, inv_d, t_short, c)) << what << ": ray " << i;
    ASSERT_EQ(any(r.o, r.d, inv_d, ref.hit ? 1.5f * ref.t : kInfinity, c), ref.hit) << what << ": ray " << i;
  }
  EXPECT_GT(hits, f.rays.size() / 4) << what << ": the rays must exercise hits";
  EXPECT_LT(ties, f.rays.size() / 1000) << what;
}

template <int N, class Isa>
void check_wide() {
  const WideBlas<N> blas(mesh());
  const std::string what = "bvh" + std::to_string(N) + " " + Isa::name;
  check_against_brute_force(
      what.c_str(),
      [&](const vec3& o, const vec3& d, const vec3& inv_d, float& tmax, SurfaceHit& h, TraceCounters& c) {
        return blas.template intersect<Isa>(o, d, inv_d, tmax, h, c);
      },
      [&](const vec3& o, const vec3& d, const vec3& inv_d, float tmax, TraceCounters& c) {
        return blas.template occluded<Isa>(o, d, inv_d, tmax, c);
      });
}

TEST(WideBvh, EveryLayoutAndIsaMatchesBruteForceOn100kRays) {
  const Blas blas(mesh());
  check_against_brute_force(
      "bvh2",
      [&](const vec3& o, const vec3& d, const vec3& inv_d, float& tmax, SurfaceHit& h, TraceCounters& c) {
        return blas.intersect(o, d, inv_d, tmax, h, c);
      },
      [&](const vec3& o, const vec3& d, const vec3& inv_d, float tmax, TraceCounters& c) {
        return blas.occluded(o, d, inv_d, tmax, c);
      });
  check_wide<4, isa::Scalar>();
  check_wide<8, isa::Scalar>();
#if defined(__SSE2__)
  check_wide<4, isa::Sse>();
#endif
#if defined(__AVX2__)
  check_wide<8, isa::Avx2>();
#endif
#if defined(__AVX512F__) && defined(__AVX512VL__)
  check_wide<8, isa::Avx512>();
#endif
}

/// A jittered height field: every ray from above aimed at a point of the
/// surface (on an edge or a vertex, where two or more triangles meet) must
/// hit it. Origin and target both lie over the inner part of the grid, so the
/// ray stays over it and has to cross the surface. A crack between
/// neighbours, e.g. from edge functions that are not exactly antisymmetric,
/// shows up as a miss.
template <class Closest>
void check_watertight(const char* what, const Mesh& m, Closest&& closest) {
  Pcg32 rng(99, 3);
  size_t misses = 0, tried = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const uvec3 t = m.triangles[std::min<size_t>(size_t(uniform(rng) * float(m.triangles.size())), m.triangles.size() - 1)];
    const vec3 a = m.positions[t[i % 3]], b = m.positions[t[(i + 1) % 3]];
    const vec3 target = i % 5 == 0 ? a : glm::mix(a, b, uniform(rng));
    if (target.x <= 0.3f || target.x >= 0.7f || target.z <= 0.3f || target.z >= 0.7f) continue;
    const vec3 o = target + vec3(0.5f * (uniform(rng) - 0.5f), 1.0f + uniform(rng), 0.5f * (uniform(rng) - 0.5f));
    const vec3 d = target - o;
    float tmax = kInfinity;
    SurfaceHit h;
    TraceCounters c;
    ++tried;
    if (!closest(o, d, inverse(d), tmax, h, c)) ++misses;
  }
  EXPECT_GT(tried, 20000u);
  EXPECT_EQ(misses, 0u) << what;
}

Mesh height_field(int cells) {
  Mesh m;
  Pcg32 rng(5, 11);
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i)
      m.positions.push_back(vec3((float(i) + 0.3f * (uniform(rng) - 0.5f)) / float(cells), 0.1f * uniform(rng),
                                 (float(j) + 0.3f * (uniform(rng) - 0.5f)) / float(cells)));
  auto v = [&](int i, int j) { return uint32_t(j * (cells + 1) + i); };
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      m.triangles.push_back(uvec3(v(i, j), v(i + 1, j), v(i + 1, j + 1)));
      m.triangles.push_back(uvec3(v(i, j), v(i + 1, j + 1), v(i, j + 1)));
    }
  m.triangle_material.assign(m.triangles.size(), 0);
  return m;
}

template <int N, class Isa>
void check_wide_watertight(const Mesh& m) {
  const WideBlas<N> blas(m);
  const std::string what = "bvh" + std::to_string(N) + " " + Isa::name;
  check_watertight(what.c_str(), m, [&](const vec3& o, const vec3& d, const vec3& inv_d, float& tmax, SurfaceHit& h,
                                        TraceCounters& c) { return blas.template intersect<Isa>(o, d, inv_d, tmax, h, c); });
}

TEST(WideBvh, NoRayThroughSharedEdgesEscapes) {
  const Mesh m = height_field(64);
  const Blas blas(m);
  check_watertight("bvh2", m, [&](const vec3& o, const vec3& d, const vec3& inv_d, float& tmax, SurfaceHit& h,
                                  TraceCounters& c) { return blas.intersect(o, d, inv_d, tmax, h, c); });
  check_wide_watertight<4, isa::Scalar>(m);
  check_wide_watertight<8, isa::Scalar>(m);
#if defined(__SSE2__)
  check_wide_watertight<4, isa::Sse>(m);
#endif
#if defined(__AVX2__)
  check_wide_watertight<8, isa::Avx2>(m);
#endif
#if defined(__AVX512F__) && defined(__AVX512VL__)
  check_wide_watertight<8, isa::Avx512>(m);
#endif
}

TEST(WideBvh, NanRaysTerminateWithoutHits) {
  const WideBlas<8> blas(mesh());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const TestRay& r : {TestRay{vec3(nan), vec3(0, 0, 1)}, TestRay{vec3(0), vec3(nan, 0, 1)},
                           TestRay{vec3(kInfinity, 0, 0), vec3(1, 0, 0)}}) {
    float tmax = kInfinity;
    SurfaceHit h;
    TraceCounters c;
    EXPECT_FALSE(blas.intersect(r.o, r.d, inverse(r.d), tmax, h, c));
    EXPECT_FALSE(blas.occluded(r.o, r.d, inverse(r.d), kInfinity, c));
    EXPECT_FALSE(blas.intersect<isa::Scalar>(r.o, r.d, inverse(r.d), tmax, h, c));
  }
}

TEST(WideBvh, EmptyAndTinyMeshes) {
  Mesh empty;
  const WideBlas<8> e(empty);
  float tmax = kInfinity;
  SurfaceHit h;
  TraceCounters c;
  EXPECT_FALSE(e.intersect(vec3(0), vec3(0, 0, 1), vec3(kInfinity, kInfinity, 1), tmax, h, c));
  Mesh one;
  one.positions = {vec3(-1, -1, 1), vec3(1, -1, 1), vec3(0, 1, 1)};
  one.triangles = {uvec3(0, 1, 2)};
  one.triangle_material = {0};
  const WideBlas<4> w(one);
  ASSERT_TRUE(w.intersect(vec3(0), vec3(0, 0, 1), vec3(kInfinity, kInfinity, 1), tmax, h, c));
  EXPECT_FLOAT_EQ(h.t, 1.0f);
  EXPECT_EQ(h.prim, 0u);
}

TEST(WideBvh, LeavesAreFullPacketsAndMemoryIsBounded) {
  const Mesh& m = mesh();
  const WideBlas<8> b8(m);
  const WideBlas<4> b4(m);
  // The SAH counts triangles in packets of four, so packets come out nearly full.
  EXPECT_LT(double(b8.packet_count()) * 4.0, 1.3 * double(m.triangle_count()) + 8.0);
  EXPECT_LE(double(b8.memory_bytes()) / double(m.triangle_count()), 64.0);
  EXPECT_LE(double(b4.memory_bytes()) / double(m.triangle_count()), 64.0);
}

}  // namespace
}  // namespace tessera
