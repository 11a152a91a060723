// The three layouts at scene level: with instances (the per-instance ray
// transform), TLAS off / on / auto, every ISA compiled in — all must agree
// with the binary BVH over a linear list; a small render must give
// the same image; `tlas: "auto"` must pick the TLAS for a field of instances.
#include "accel/accel.h"
#include "io/gltf_loader.h"
#include "core/pcg32.h"
#include "scheduler/render_scene.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>

namespace tessera {
namespace {

float uniform(Pcg32& r) { return r.next_float(); }

/// An icosahedron-ish blob instanced 60 times with random rotations, scales
/// (one mirrored) and translations, overlapping here and there, on a floor.
Scene instanced_scene() {
  test::GltfBuilder b;
  const int mat = b.material(vec3(0.5f));
  const float t = 1.618034f;
  const std::vector<vec3> ico = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const std::vector<uint32_t> idx = {0, 11, 5, 0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                                     4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3, 9,  4, 3,  4,  2, 3, 2, 6, 3,
                                     6, 8, 3, 8,  9, 4, 9, 5, 2, 4, 11, 6, 2,  10, 8, 6, 7, 9, 8, 1};
  const int blob = b.mesh(ico, idx, mat);
  const int floor = b.mesh({{-20, 0, -20}, {20, 0, -20}, {20, 0, 20}, {-20, 0, 20}}, {0, 2, 1, 0, 3, 2}, mat);
  b.node(floor);
  Pcg32 rng(3, 9);
  for (int i = 0; i < 60; ++i) {
    mat4 m = glm::translate(mat4(1.0f), vec3(20.0f * uniform(rng) - 10.0f, 1.0f + 2.0f * uniform(rng),
                                             20.0f * uniform(rng) - 10.0f));
    m = glm::rotate(m, 6.0f * uniform(rng), glm::normalize(vec3(uniform(rng), uniform(rng), uniform(rng)) + 0.1f));
    m = glm::scale(m, vec3(0.3f + uniform(rng)) * vec3(i == 7 ? -1.0f : 1.0f, 1.0f, 1.0f));
    b.node(blob, m);
  }
  b.perspective_camera(glm::translate(mat4(1.0f), vec3(0, 5, 25)), 0.8f);
  return b.load();
}

struct Query {
  bool hit;
  float t;
  uint32_t instance, prim;
  bool occluded_short, occluded_long;
};

template <class A>
std::vector<Query> run(const A& accel, const std::vector<Ray>& rays) {
  std::vector<Query> out;
  for (const Ray& r0 : rays) {
    Ray r = r0;
    SurfaceHit h;
    TraceCounters c;
    Query q{};
    q.hit = accel.intersect(r, h, c);
    q.t = r.tmax;
    q.instance = q.hit ? h.instance : 0;
    q.prim = q.hit ? h.prim : 0;
    Ray s = r0;
    s.tmax = q.hit ? 0.5f * q.t : 30.0f;
    q.occluded_short = accel.occluded(s, c);
    s.tmax = q.hit ? 1.5f * q.t : 1e30f;
    q.occluded_long = accel.occluded(s, c);
    out.push_back(q);
  }
  return out;
}

std::vector<Ray> scene_rays(const Scene& s, size_t n) {
  const AABB b = s.world_bounds();
  Pcg32 rng(17, 1);
  std::vector<Ray> rays;
  for (size_t i = 0; i < n; ++i) {
    const vec3 o = b.lo + (b.hi - b.lo) * vec3(uniform(rng), 0.2f + 0.8f * uniform(rng), uniform(rng));
    const vec3 d = vec3(uniform(rng), uniform(rng), uniform(rng)) - 0.5f;
    rays.emplace_back(o, d);
  }
  return rays;
}

void expect_same(const std::vector<Query>& ref, const std::vector<Query>& q, const std::string& what) {
  size_t hits = 0, ties = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    ASSERT_EQ(q[i].hit, ref[i].hit) << what << " ray " << i;
    ASSERT_EQ(std::bit_cast<uint32_t>(q[i].t), std::bit_cast<uint32_t>(ref[i].t)) << what << " ray " << i;
    if (q[i].hit) {
      ++hits;
      if (q[i].instance != ref[i].instance || q[i].prim != ref[i].prim) ++ties;
    }
    ASSERT_FALSE(q[i].occluded_short && ref[i].hit) << what << " ray " << i;
    ASSERT_EQ(q[i].occluded_long, ref[i].occluded_long) << what << " ray " << i;
  }
  EXPECT_GT(hits, ref.size() / 5) << what;
  EXPECT_LT(ties, ref.size() / 1000 + 1) << what;
}

template <int N, class Isa>
void check_layout(const Scene& scene, const std::vector<Ray>& rays, const std::vector<Query>& ref) {
  for (TlasMode m : {TlasMode::Off, TlasMode::On, TlasMode::Auto}) {
    AccelInfo info;
    const WideAccel<N, Isa> accel(scene, m, info);
    expect_same(ref, run(accel, rays),
                "bvh" + std::to_string(N) + " " + Isa::name + " tlas " + std::string(tlas_mode_name(m)));
    if (m == TlasMode::On) {
      EXPECT_TRUE(accel.tlas_used());
    } else if (m == TlasMode::Off) {
      EXPECT_FALSE(accel.tlas_used());
    }
  }
}

TEST(AccelLayouts, AllLayoutsIsasAndTlasModesAgree) {
  const Scene scene = instanced_scene();
  const std::vector<Ray> rays = scene_rays(scene, 20000);
  AccelInfo info;
  const Bvh2Accel seed(scene, TlasMode::Off, info);
  const std::vector<Query> ref = run(seed, rays);
  {
    AccelInfo i2;
    const Bvh2Accel seed_tlas(scene, TlasMode::On, i2);
    expect_same(ref, run(seed_tlas, rays), "bvh2 tlas on");
  }
  check_layout<4, isa::Scalar>(scene, rays, ref);
  check_layout<8, isa::Scalar>(scene, rays, ref);
#if defined(__SSE2__)
  check_layout<4, isa::Sse>(scene, rays, ref);
#endif
#if defined(__AVX2__)
  check_layout<8, isa::Avx2>(scene, rays, ref);
#endif
#if defined(__AVX512F__) && defined(__AVX512VL__)
  check_layout<8, isa::Avx512>(scene, rays, ref);
#endif
  // And through the public Accel, as the renderer uses it.
  for (AccelType t : {AccelType::Bvh2, AccelType::Bvh4, AccelType::Bvh8}) {
    const Accel accel(scene, TlasMode::Auto, t);
    EXPECT_EQ(accel.info().accel, t);
    expect_same(ref, run(accel, rays), std::string(accel_type_name(t)) + " via Accel");
  }
}

TEST(AccelLayouts, SameImageAsBvh2) {
  const Scene scene = load_gltf_file(test::source_path("scenes/cornell-bunny.gltf"));
  RenderConfig cfg;
  cfg.width = 40;
  cfg.height = 40;
  cfg.spp = {2, 1};
  cfg.max_depth = 4;
  cfg.threads = 2;
  ArenaPool pool;
  cfg.accel = AccelType::Bvh2;
  const RenderResult ref = render_scene(pool, scene, cfg);
  for (AccelType t : {AccelType::Bvh4, AccelType::Bvh8}) {
    cfg.accel = t;
    const RenderResult r = render_scene(pool, scene, cfg);
    EXPECT_EQ(r.stats.accel.accel, t);
    EXPECT_EQ(r.stats.counters.rays(), ref.stats.counters.rays()) << accel_type_name(t);
    // The hits are bit-identical, so every path and every pixel sum is too.
    ASSERT_EQ(r.film.pixels().size(), ref.film.pixels().size());
    size_t differ = 0, first = ref.film.pixels().size();
    for (size_t i = 0; i < ref.film.pixels().size(); ++i) {
      const FilmPixel &p = ref.film.pixels()[i], &q = r.film.pixels()[i];
      bool same = p.n == q.n && p.opaque == q.opaque;
      for (int c = 0; c < 3; ++c) same = same && p.sum[c] == q.sum[c] && p.sum_sq[c] == q.sum_sq[c];
      if (!same && differ++ == 0) first = i;
    }
    EXPECT_EQ(differ, 0u) << accel_type_name(t) << ": first differing pixel " << first;
  }
}

TEST(AccelLayouts, AutoPicksTheTlasForAFieldOfInstances) {
  const Scene field = load_gltf_file(test::source_path("scenes/bunny-field.gltf"));
  ASSERT_GT(field.instances.size(), 1000u);
  for (AccelType t : {AccelType::Bvh2, AccelType::Bvh4, AccelType::Bvh8}) {
    const Accel a(field, TlasMode::Auto, t);
    EXPECT_TRUE(a.info().tlas_used) << accel_type_name(t) << ": " << a.info().tlas_reason;
    EXPECT_GT(a.info().tlas_cost_list_ns, 10.0 * a.info().tlas_cost_tlas_ns) << accel_type_name(t);
  }
}

TEST(AccelLayouts, CostModelPrefersTheListForOneInstance) {
  for (AccelType t : {AccelType::Bvh2, AccelType::Bvh4, AccelType::Bvh8}) {
    AccelInfo info;
    EXPECT_FALSE(tlas_cost_model_prefers_tlas(t, 1, 1.0, info)) << accel_type_name(t);
    EXPECT_TRUE(tlas_cost_model_prefers_tlas(t, 1000, 10.0, info)) << accel_type_name(t);
  }
}

// tlas "auto" on cornell-bunny (7 instances), per layout: the choice is the
// cheaper of the cost model's two estimates, built from the constants the
// model documents (accel/accel.cpp: 4.9 ns per listed box; a TLAS a + b per
// node visit), it is the one the README states (a list for bvh2 and bvh4, a
// TLAS for bvh8), and a render's stats report that choice and those figures.
TEST(AccelLayouts, AutoOnCornellBunnyTakesTheCheaperEstimateAndTheStatsSaySo) {
  const Scene scene = load_gltf_file(test::source_path("scenes/cornell-bunny.gltf"));
  ASSERT_EQ(scene.instances.size(), 7u);
  struct Layout {
    AccelType type;
    double tlas_fixed_ns, tlas_visit_ns;
    bool readme_tlas;
  };
  for (const Layout& l : {Layout{AccelType::Bvh2, 4.6, 21.3, false}, Layout{AccelType::Bvh4, -5.2, 17.3, false},
                          Layout{AccelType::Bvh8, -4.4, 18.6, true}}) {
    const std::string name(accel_type_name(l.type));
    SCOPED_TRACE(name);
    RenderConfig cfg;
    cfg.width = cfg.height = 4;
    cfg.spp = {1, 1};
    cfg.accel = l.type;
    cfg.tlas = TlasMode::Auto;
    ArenaPool pool;
    const nlohmann::json st = render_scene(pool, scene, cfg).stats.to_json();
    const std::string reason = st["tlas_reason"];
    const double list_ns = st["tlas_cost_ns"]["list"], tlas_ns = st["tlas_cost_ns"]["tlas"];
    // The node visits the model estimated, as the reason prints them.
    const size_t open = reason.find(" node visits)");
    ASSERT_NE(open, std::string::npos) << reason;
    const double visits = std::stod(reason.substr(reason.rfind('(', open) + 1));
    EXPECT_GE(visits, 1.0) << "every ray visits the root";
    EXPECT_LE(visits, 6.0) << "7 leaves need at most 6 inner nodes";
    if (l.type == AccelType::Bvh8) {
      EXPECT_EQ(visits, 1.0) << "7 instances fit one 8-wide root";
    }
    EXPECT_NEAR(list_ns, 7 * 4.9, 1e-9);
    // The reason prints the visits to 2 decimals.
    EXPECT_NEAR(tlas_ns, l.tlas_fixed_ns + visits * l.tlas_visit_ns, 0.005 * l.tlas_visit_ns + 1e-9);
    const bool cheaper_tlas = tlas_ns < list_ns;
    EXPECT_EQ(st["tlas"], cheaper_tlas ? "on" : "off") << reason;
    EXPECT_EQ(cheaper_tlas, l.readme_tlas) << reason;
    EXPECT_EQ(st["accel"], name);
    EXPECT_NE(reason.find(cheaper_tlas ? "built a TLAS" : "linear list is cheaper"), std::string::npos) << reason;
    // The accel built on its own makes the same choice as the render reports.
    EXPECT_EQ(Accel(scene, TlasMode::Auto, l.type).info().tlas_used, cheaper_tlas);
  }
}

TEST(AccelLayouts, InfoReportsLayoutMemoryAndBuild) {
  const Scene scene = load_gltf_file(test::source_path("scenes/cornell-bunny.gltf"));
  for (AccelType t : {AccelType::Bvh2, AccelType::Bvh4, AccelType::Bvh8}) {
    const Accel a(scene, TlasMode::Off, t);
    const AccelInfo& i = a.info();
    EXPECT_EQ(i.triangles, size_t(69451 + 12)) << accel_type_name(t);
    EXPECT_GT(i.bvh_nodes, 0u);
    EXPECT_GT(i.bvh_leaves, 0u);
    EXPECT_GT(i.build_seconds, 0.0);
    EXPECT_FALSE(i.isa.empty());
    if (t != AccelType::Bvh2) {
      EXPECT_LE(i.bytes_per_triangle(), 64.0) << accel_type_name(t);
    }
  }
}

}  // namespace
}  // namespace tessera
