// The scene-level structure: tlas "off" (linear list), "on" (a BVH over the
// instances) and "auto" find the same closest hits and agree on occlusion,
// on a generated scene of many rotated, scaled and mirrored instances and on
// bunny-field.gltf; the instanced hits match a world-space brute force; and
// nodes that reference one mesh share one BLAS.
#include "accel/accel.h"
#include "io/gltf_loader.h"
#include "support/random_unit.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <random>

namespace tessera {
namespace {

using test::random_unit;

Mesh soup(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Mesh m;
  for (size_t i = 0; i < n; ++i) {
    const vec3 c(u(rng), u(rng), u(rng));
    const uint32_t b = uint32_t(m.positions.size());
    for (int k = 0; k < 3; ++k) m.positions.push_back(c + 0.3f * vec3(u(rng), u(rng), u(rng)));
    m.triangles.emplace_back(b, b + 1, b + 2);
    m.triangle_material.push_back(0);
  }
  return m;
}

/// Three meshes, 400 instances in a 20³ region: random rotations,
/// non-uniform scales from 0.2 to 3, a third of them mirrored, some identity.
Scene instanced_scene() {
  Scene s;
  s.materials.push_back(Material{});
  s.meshes.push_back(soup(1, 1));
  s.meshes.push_back(soup(40, 2));
  s.meshes.push_back(soup(300, 3));
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), us(0.2f, 3.0f);
  for (int i = 0; i < 400; ++i) {
    const uint32_t mesh = uint32_t(i % 3);
    if (i % 50 == 0) {
      s.add_instance(mesh, mat4(1.0f), "identity");
      continue;
    }
    mat4 m = glm::translate(mat4(1.0f), 10.0f * vec3(u(rng), u(rng), u(rng)));
    m = glm::rotate(m, kPi * u(rng), random_unit(rng));
    vec3 scale(us(rng), us(rng), us(rng));
    if (i % 3 == 1) scale[(i / 3) % 3] *= -1.0f;  // a mirror
    m = glm::scale(m, scale);
    s.add_instance(mesh, m);
  }
  return s;
}

std::vector<Ray> random_rays(const Scene& s, size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), u01(0.0f, 1.0f);
  std::uniform_int_distribution<size_t> inst(0, s.instances.size() - 1);
  const AABB b = s.world_bounds();
  std::vector<Ray> rays;
  for (size_t i = 0; i < n; ++i) {
    const vec3 o = b.center() + 0.6f * b.extent() * vec3(u(rng), u(rng), u(rng));
    if (i % 2) {
      rays.emplace_back(o, random_unit(rng));
      continue;
    }
    // Aimed at a point of a random instance's random triangle.
    const Instance& in = s.instances[inst(rng)];
    const Mesh& m = s.meshes[in.mesh];
    const uvec3 t = m.triangles[std::uniform_int_distribution<size_t>(0, m.triangles.size() - 1)(rng)];
    float b1 = u01(rng), b2 = u01(rng);
    if (b1 + b2 > 1.0f) b1 = 1.0f - b1, b2 = 1.0f - b2;
    const vec3 p = (1.0f - b1 - b2) * m.positions[t.x] + b1 * m.positions[t.y] + b2 * m.positions[t.z];
    rays.emplace_back(o, vec3(in.to_world * vec4(p, 1.0f)) - o);
  }
  return rays;
}

struct Hit {
  bool found;
  float t;
  uint32_t instance, prim;
};

Hit closest(const Accel& a, Ray r) {
  SurfaceHit h;
  TraceCounters c;
  const bool f = a.intersect(r, h, c);
  return {f, f ? r.tmax : kInfinity, h.instance, h.prim};
}

/// The three modes must agree ray by ray: hit/miss exactly, t to rounding of
/// which candidate shrank tmax first, the hit object except in exact ties.
void expect_modes_agree(const Scene& s, const std::vector<Ray>& rays, const char* what) {
  const Accel off(s, TlasMode::Off), on(s, TlasMode::On), aut(s, TlasMode::Auto);
  EXPECT_FALSE(off.info().tlas_used);
  EXPECT_TRUE(on.info().tlas_used);
  EXPECT_FALSE(off.info().tlas_reason.empty());
  EXPECT_FALSE(aut.info().tlas_reason.empty());
  size_t hits = 0, mismatches = 0, same_object = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    const Hit a = closest(off, rays[i]);
    for (const Accel* other : {&on, &aut}) {
      const Hit b = closest(*other, rays[i]);
      const bool ok = a.found == b.found && (!a.found || std::abs(a.t - b.t) <= 1e-6f * a.t);
      if (!ok && ++mismatches <= 5)
        ADD_FAILURE() << what << " ray " << i << ": off " << a.found << " t " << a.t << " inst " << a.instance
                      << ", " << (other == &on ? "on" : "auto") << " " << b.found << " t " << b.t << " inst "
                      << b.instance;
      // Coincident copies (the identity instances of one mesh) tie exactly:
      // which copy wins depends on the visit order, not on correctness.
      const bool exact_copy_tie = a.t == b.t && a.prim == b.prim &&
                                  s.instances[a.instance].mesh == s.instances[b.instance].mesh;
      same_object += a.found && b.found && ((a.instance == b.instance && a.prim == b.prim) || exact_copy_tie);
    }
    hits += a.found;
    // Occlusion: within the closest hit's distance, and just short of it.
    TraceCounters c;
    for (const Accel* acc : {&off, &on, &aut}) {
      Ray r = rays[i];
      EXPECT_EQ(acc->occluded(r, c), a.found) << what << " ray " << i;
      if (a.found) {
        r.tmax = a.t * (1.0f + 1e-5f);
        EXPECT_TRUE(acc->occluded(r, c)) << what << " ray " << i;
        r.tmax = a.t * (1.0f - 1e-5f);
        EXPECT_FALSE(acc->occluded(r, c)) << what << " ray " << i;
      }
    }
  }
  EXPECT_EQ(mismatches, 0u) << what;
  EXPECT_GT(hits, rays.size() / 4) << what;
  EXPECT_GE(same_object, 2 * hits - hits / 1000) << what << ": the hit object differs beyond ties";
}

TEST(Tlas, ModesAgreeOnManyTransformedInstances) {
  const Scene s = instanced_scene();
  const Accel aut(s, TlasMode::Auto);
  EXPECT_TRUE(aut.info().tlas_used) << aut.info().tlas_reason;  // 400 instances
  expect_modes_agree(s, random_rays(s, 20000, 7), "generated");
}

// Independent check of the instancing itself (object-space rays, mirrors,
// non-normalised directions keeping world t): triangles moved to world space
// and tested by brute force agree on hit/miss (up to rounding near
// silhouettes) and on t.
TEST(Tlas, InstancedHitsMatchWorldSpaceBruteForce) {
  const Scene s = instanced_scene();
  std::vector<std::array<vec3, 3>> world;
  std::vector<std::pair<uint32_t, uint32_t>> owner;
  for (uint32_t i = 0; i < s.instances.size(); ++i) {
    const Instance& in = s.instances[i];
    const Mesh& m = s.meshes[in.mesh];
    for (uint32_t k = 0; k < m.triangles.size(); ++k) {
      const uvec3 t = m.triangles[k];
      world.push_back({vec3(in.to_world * vec4(m.positions[t.x], 1.0f)), vec3(in.to_world * vec4(m.positions[t.y], 1.0f)),
                       vec3(in.to_world * vec4(m.positions[t.z], 1.0f))});
      owner.emplace_back(i, k);
    }
  }
  const Accel on(s, TlasMode::On);
  const std::vector<Ray> rays = random_rays(s, 1500, 8);
  size_t disagree = 0, hits = 0;
  for (const Ray& r : rays) {
    const WatertightRay wr(r);
    float t = kInfinity;
    size_t best = 0;
    for (size_t j = 0; j < world.size(); ++j) {
      TriangleHit h;
      if (intersect_triangle(wr, world[j][0], world[j][1], world[j][2], t, h)) {
        t = h.t;
        best = j;
      }
    }
    const Hit a = closest(on, r);
    const bool want = t < kInfinity;
    hits += want;
    if (a.found != want) {
      ++disagree;
      continue;
    }
    if (!want) continue;
    // Both round world coordinates of size ~10 (ulp ~1e-6): relative plus
    // absolute tolerance, in units of the (unnormalised) direction.
    const float tol = 1e-4f * t + 1e-5f / glm::length(r.direction());
    const bool same = a.instance == owner[best].first && a.prim == owner[best].second;
    EXPECT_NEAR(a.t, t, tol) << (same ? "same triangle" : "a different triangle, not a tie");
  }
  EXPECT_GT(hits, rays.size() / 4);
  EXPECT_LE(disagree, rays.size() / 500) << "hit/miss differs beyond silhouette rounding";
}

TEST(Tlas, SingleInstanceAndAutoThreshold) {
  Scene s;
  s.materials.push_back(Material{});
  s.meshes.push_back(soup(50, 9));
  s.add_instance(0, mat4(1.0f));
  expect_modes_agree(s, random_rays(s, 2000, 10), "one instance");
  // "auto": one instance never gets a TLAS (nothing to cull); 64 in a row
  // cost the list 64 box tests and a TLAS a few node visits (the cost model,
  // accel.cpp).
  for (AccelType type : {AccelType::Bvh2, AccelType::Bvh4, AccelType::Bvh8}) {
    const Accel one(s, TlasMode::Auto, type);
    EXPECT_FALSE(one.info().tlas_used) << one.info().tlas_reason;
  }
  for (size_t i = 1; i < 64; ++i) s.add_instance(0, glm::translate(mat4(1.0f), vec3(3.0f * float(i), 0.0f, 0.0f)));
  for (AccelType type : {AccelType::Bvh2, AccelType::Bvh4, AccelType::Bvh8}) {
    const Accel row(s, TlasMode::Auto, type);
    EXPECT_TRUE(row.info().tlas_used) << row.info().tlas_reason;
    EXPECT_GT(row.info().tlas_cost_list_ns, row.info().tlas_cost_tlas_ns);
  }
  expect_modes_agree(s, random_rays(s, 2000, 11), "64 instances");
}

// bunny-field.gltf: one bunny mesh instanced 1,024 times. Camera rays over
// the image (a 48×27 grid) through all three modes, and one BLAS per mesh.
TEST(Tlas, BunnyFieldModesAgreeAndShareOneBlas) {
  const Scene s = load_gltf_file(test::source_path("scenes/bunny-field.gltf"));
  ASSERT_EQ(s.instances.size(), 1026u);
  ASSERT_EQ(s.meshes.size(), 3u);
  std::vector<Ray> rays;
  const float aspect = 16.0f / 9.0f;
  ASSERT_EQ(s.cameras.size(), 1u);
  for (int y = 0; y < 27; ++y)
    for (int x = 0; x < 48; ++x) rays.push_back(s.cameras[0].generate_ray((x + 0.5f) / 48.0f, (y + 0.5f) / 27.0f, aspect));
  expect_modes_agree(s, rays, "bunny-field");
  const Accel a(s, TlasMode::Auto);
  EXPECT_TRUE(a.info().tlas_used) << a.info().tlas_reason;
  EXPECT_EQ(a.info().blas_count, 3u);
  // Memory is one BLAS per mesh plus a small TLAS, not 1,024 bunnies.
  size_t blas_bytes = 0;
  for (const Mesh& m : s.meshes) blas_bytes += Blas(m).memory_bytes();
  const Accel a2(s, TlasMode::Auto, AccelType::Bvh2);
  EXPECT_EQ(a2.info().blas_memory_bytes, blas_bytes);
  EXPECT_LT(a2.info().memory_bytes, blas_bytes + 1026 * 2 * (sizeof(BvhNode) + sizeof(uint32_t)));
  // The wide layouts: the TLAS (one instance per leaf, unused slots padded)
  // adds under half an 8-wide node per instance.
  for (AccelType type : {AccelType::Bvh4, AccelType::Bvh8}) {
    const Accel w(s, TlasMode::Auto, type);
    EXPECT_EQ(w.info().blas_count, 3u);
    EXPECT_GT(w.info().blas_memory_bytes, 0u);
    EXPECT_LT(w.info().memory_bytes, w.info().blas_memory_bytes + 1026 * sizeof(WideNode<8>) / 2);
  }
}

TEST(Tlas, NodesReferencingOneMeshBuildOneBlas) {
  test::GltfBuilder b;
  const int mat = b.material(vec3(0.5f));
  const int mesh = b.mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2}, mat);
  const int other = b.mesh({{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}, {0, 1, 2}, mat);
  for (int i = 0; i < 50; ++i) b.node(mesh, glm::translate(mat4(1.0f), vec3(float(i), 0.0f, 0.0f)));
  b.node(other);
  b.node(other, glm::scale(mat4(1.0f), vec3(2.0f)));
  const Scene s = b.load();
  EXPECT_EQ(s.meshes.size(), 2u);
  EXPECT_EQ(s.instances.size(), 52u);
  for (TlasMode mode : {TlasMode::Off, TlasMode::On, TlasMode::Auto}) {
    const Accel a(s, mode);
    EXPECT_EQ(a.info().blas_count, 2u);
  }
}

}  // namespace
}  // namespace tessera
