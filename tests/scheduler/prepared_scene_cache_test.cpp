// The prepared-scene cache: a second render of the same scene object with the
// same accel and tlas reuses the built accel and light table and gives the
// bit-identical image of a cold render (for several thread counts, and after
// an eviction and rebuild); other accels, other scenes and dead scene objects
// are not confused with it; the byte budget holds; concurrent askers of one
// key share one build; image environments are kept by key beside them.
#include "scheduler/prepared_scene.h"
#include "scheduler/render_scene.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <thread>

namespace tessera {
namespace {

std::shared_ptr<const Scene> bunny() {
  static const std::shared_ptr<const Scene> s =
      std::make_shared<const Scene>(load_gltf_file(test::source_path("scenes/cornell-bunny.gltf")));
  return s;
}

std::shared_ptr<const Scene> box(float albedo) {
  test::GltfBuilder b;
  b.node(test::box_mesh(b, vec3(-1.0f), vec3(1.0f), b.material(vec3(albedo), vec3(0.5f))));
  return std::make_shared<const Scene>(b.load());
}

RenderConfig config(int threads) {
  RenderConfig cfg;
  cfg.width = cfg.height = 24;
  cfg.spp = {2, 1};
  cfg.max_depth = 4;
  cfg.threads = threads;
  return cfg;
}

bool same_bits(const Film& a, const Film& b) {
  if (a.pixels().size() != b.pixels().size()) return false;
  for (size_t i = 0; i < a.pixels().size(); ++i) {
    const FilmPixel &p = a.pixels()[i], &q = b.pixels()[i];
    if (std::memcmp(p.sum, q.sum, sizeof p.sum) != 0 || std::memcmp(p.sum_sq, q.sum_sq, sizeof p.sum_sq) != 0 || p.n != q.n)
      return false;
  }
  return true;
}

RenderResult render(const std::shared_ptr<const Scene>& s, const RenderConfig& cfg, PreparedSceneCache* cache) {
  ArenaPool pool;
  RenderCallbacks cb;
  if (cache) {
    const PreparedSceneCache::Lookup l = cache->get(s, cfg.tlas, cfg.accel);
    cb.prepared = l.prepared;
    cb.prepared_reused = l.hit;
  }
  return render_scene(pool, *s, cfg, cb);
}

TEST(PreparedSceneCache, ASecondRenderReusesTheBuildAndGivesTheSameBits) {
  PreparedSceneCache cache(size_t(1) << 30);
  for (const int threads : {1, 2}) {
    const RenderResult cold = render(bunny(), config(threads), nullptr);
    EXPECT_FALSE(cold.stats.accel_cached);
    const RenderResult first = render(bunny(), config(threads), &cache);
    const RenderResult second = render(bunny(), config(threads), &cache);
    EXPECT_EQ(first.stats.accel_cached, threads != 1);  // built for the first render, reused after
    EXPECT_TRUE(second.stats.accel_cached);
    EXPECT_TRUE(same_bits(cold.film, first.film)) << threads << " threads";
    EXPECT_TRUE(same_bits(cold.film, second.film)) << threads << " threads";
    EXPECT_LT(second.stats.build_seconds, cold.stats.build_seconds) << "the reused build still cost its build time";
  }
  const PreparedSceneCache::Stats st = cache.stats();
  EXPECT_EQ(st.misses, 1u);  // one build for both thread counts
  EXPECT_EQ(st.hits, 3u);
  EXPECT_EQ(st.entries, 1u);
  EXPECT_GT(st.bytes, 1u << 20);  // 69k triangles' BVH
}

TEST(PreparedSceneCache, OtherAccelsAndOtherScenesAreOtherEntries) {
  PreparedSceneCache cache(size_t(1) << 30);
  const auto a = cache.get(bunny(), TlasMode::Auto, AccelType::Bvh8);
  const auto b = cache.get(bunny(), TlasMode::Auto, AccelType::Bvh2);
  const auto c = cache.get(bunny(), TlasMode::Off, AccelType::Bvh8);
  const auto d = cache.get(bunny(), TlasMode::Auto, AccelType::Bvh8);
  EXPECT_FALSE(a.hit || b.hit || c.hit);
  EXPECT_TRUE(d.hit);
  EXPECT_EQ(d.prepared, a.prepared);
  EXPECT_NE(b.prepared, a.prepared);
  EXPECT_EQ(b.prepared->accel.info().accel, AccelType::Bvh2);
  // An equal scene in another object (a file that changed is reloaded as one) builds anew.
  const auto s1 = box(0.5f), s2 = box(0.5f);
  EXPECT_FALSE(cache.get(s1, TlasMode::Auto, AccelType::Bvh8).hit);
  EXPECT_FALSE(cache.get(s2, TlasMode::Auto, AccelType::Bvh8).hit);
  EXPECT_TRUE(cache.get(s1, TlasMode::Auto, AccelType::Bvh8).hit);
}

TEST(PreparedSceneCache, AnEntryDiesWithItsScene) {
  PreparedSceneCache cache(size_t(1) << 30);
  {
    const auto s = box(0.5f);
    (void)cache.get(s, TlasMode::Auto, AccelType::Bvh8);
    EXPECT_EQ(cache.stats().entries, 1u);
  }
  (void)cache.get(box(0.7f), TlasMode::Auto, AccelType::Bvh8);  // any lookup drops the dead
  const PreparedSceneCache::Stats st = cache.stats();
  EXPECT_EQ(st.entries, 1u);
  EXPECT_EQ(st.misses, 2u);
}

/// The bytes one build of the bunny holds.
size_t bunny_bytes(AccelType a) { return PreparedScene(*bunny(), TlasMode::Auto, a).bytes(); }

TEST(PreparedSceneCache, TheBudgetHoldsAndAnEvictedSceneRebuildsTheSameImage) {
  const size_t b8 = bunny_bytes(AccelType::Bvh8), b4 = bunny_bytes(AccelType::Bvh4);
  PreparedSceneCache cache(std::max(b8, b4) + std::min(b8, b4) / 2);  // room for either build, not both
  const RenderResult first = render(bunny(), config(2), &cache);
  EXPECT_EQ(cache.stats().entries, 1u);
  RenderConfig bvh4 = config(2);
  bvh4.accel = AccelType::Bvh4;
  (void)render(bunny(), bvh4, &cache);  // evicts the bvh8 entry
  PreparedSceneCache::Stats st = cache.stats();
  EXPECT_LE(st.bytes, cache.budget_bytes());
  EXPECT_EQ(st.evictions, 1u);
  const RenderResult again = render(bunny(), config(2), &cache);  // rebuilt
  st = cache.stats();
  EXPECT_EQ(st.misses, 3u);
  EXPECT_LE(st.bytes, cache.budget_bytes());
  EXPECT_TRUE(same_bits(first.film, again.film));
  // A budget of nothing keeps nothing.
  PreparedSceneCache none(0);
  EXPECT_FALSE(none.get(bunny(), TlasMode::Auto, AccelType::Bvh8).hit);
  EXPECT_FALSE(none.get(bunny(), TlasMode::Auto, AccelType::Bvh8).hit);
  EXPECT_EQ(none.stats().bytes, 0u);
}

TEST(PreparedSceneCache, ConcurrentAskersShareOneBuild) {
  PreparedSceneCache cache(size_t(1) << 30);
  const auto s = box(0.3f);
  std::vector<std::shared_ptr<const PreparedScene>> got(8);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < got.size(); ++i)
    threads.emplace_back([&, i] { got[i] = cache.get(s, TlasMode::Auto, AccelType::Bvh8).prepared; });
  for (std::thread& t : threads) t.join();
  for (const auto& p : got) EXPECT_EQ(p, got[0]);
  EXPECT_EQ(cache.stats().misses, 1u);
  EXPECT_EQ(cache.stats().hits, got.size() - 1);
}

std::shared_ptr<const PreparedEnvironment> environment(float radiance) {
  EnvironmentSpec spec;
  spec.kind = EnvironmentSpec::Kind::Image;
  return std::make_shared<const PreparedEnvironment>(spec, RgbImage{64, 32, std::vector<float>(64 * 32 * 3, radiance)});
}

TEST(PreparedSceneCache, EnvironmentsAreFoundByKeyAndHeldToTheSameBudget) {
  const size_t e = environment(1.0f)->bytes();
  EXPECT_GT(e, 64u * 32u * 3u * sizeof(float));  // the map and its distribution
  PreparedSceneCache cache(e * 5 / 2);           // room for two
  int builds = 0;
  auto get = [&](const std::string& key) {
    return cache.get_environment(key, [&] {
      ++builds;
      return environment(1.0f);
    });
  };
  const auto a = get("a");
  const auto a2 = get("a");
  EXPECT_FALSE(a.hit);
  EXPECT_TRUE(a2.hit);
  EXPECT_EQ(a2.prepared, a.prepared);
  (void)get("b");
  (void)get("c");  // evicts a, the least recently used
  PreparedSceneCache::Stats st = cache.stats();
  EXPECT_LE(st.bytes, cache.budget_bytes());
  EXPECT_EQ(st.entries, 2u);
  EXPECT_EQ(st.evictions, 1u);
  EXPECT_FALSE(get("a").hit);
  EXPECT_TRUE(get("c").hit);
  EXPECT_EQ(builds, 4);
  st = cache.stats();
  EXPECT_EQ(st.environment_hits, 2u);
  EXPECT_EQ(st.environment_misses, 4u);
  EXPECT_EQ(st.hits + st.misses, 0u);  // the scenes' counters are apart

  // A build that throws leaves nothing behind: the next ask builds again.
  for (int i = 0; i < 2; ++i)
    EXPECT_THROW((void)cache.get_environment("bad", [&]() -> std::shared_ptr<const PreparedEnvironment> {
      ++builds;
      throw std::runtime_error("unreadable map");
    }),
                 std::runtime_error);
  EXPECT_EQ(builds, 6);
}

}  // namespace
}  // namespace tessera
