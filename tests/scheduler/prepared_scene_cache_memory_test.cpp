// The prepared-scene cache's byte budget bounds the process's memory, not
// only its own count: builds of many distinct scenes, ten times the budget in
// all, grow the resident set by about the budget, not by all of them. A
// process of its own, so that the resident set is this test's alone.
#include "scheduler/prepared_scene.h"
#include "io/gltf_loader.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace tessera {
namespace {

/// VmRSS of this process, in bytes.
size_t resident_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return size_t(std::stoull(line.substr(6))) * 1024;
  ADD_FAILURE() << "no VmRSS in /proc/self/status";
  return 0;
}

TEST(PreparedSceneCacheMemory, ResidentMemoryGrowsByTheBudgetNotByEveryBuild) {
  const Scene bunny = load_gltf_file(test::source_path("scenes/cornell-bunny.gltf"));
  const size_t build = PreparedScene(bunny, TlasMode::Auto, AccelType::Bvh8).bytes();
  constexpr int kScenes = 40, kBudgetBuilds = 3;
  // Distinct scene objects (as distinct files or inline scenes are), all
  // alive, so that no entry leaves for want of its scene.
  std::vector<std::shared_ptr<const Scene>> scenes;
  for (int i = 0; i < kScenes; ++i) scenes.push_back(std::make_shared<const Scene>(bunny));
  PreparedSceneCache cache(kBudgetBuilds * build);

  const size_t before = resident_bytes();
  for (const auto& s : scenes) {
    const PreparedSceneCache::Lookup l = cache.get(s, TlasMode::Auto, AccelType::Bvh8);
    EXPECT_FALSE(l.hit);
    ASSERT_LE(cache.stats().bytes, cache.budget_bytes());
  }
  const size_t grown = resident_bytes() - std::min(before, resident_bytes());

  const PreparedSceneCache::Stats st = cache.stats();
  EXPECT_EQ(st.entries, size_t(kBudgetBuilds));
  EXPECT_EQ(st.evictions, uint64_t(kScenes - kBudgetBuilds));
  // The budget's builds, one build under way, and the allocator's slack:
  // the builds run on TBB's threads, and glibc keeps what one thread frees
  // in that thread's arena (measured: up to 42 MiB grown with 11 MiB in the
  // budget), under half of what keeping every build would take.
  const size_t bound = cache.budget_bytes() + 12 * build + (8u << 20);
  RecordProperty("grown_kib", std::to_string(grown / 1024));
  RecordProperty("bound_kib", std::to_string(bound / 1024));
  EXPECT_LT(grown, bound) << "resident set grew " << grown / 1024 << " KiB over " << kScenes << " builds of "
                          << build / 1024 << " KiB, budget " << cache.budget_bytes() / 1024 << " KiB";
  EXPECT_LT(bound, size_t(kScenes) * build / 2);  // the check tells a bounded cache from an unbounded one
}

}  // namespace
}  // namespace tessera
