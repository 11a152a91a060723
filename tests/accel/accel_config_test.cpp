// The `accel` config key: accepted values, the error naming the key, the
// JSON round trip, and the render stats reporting what was used.
#include "render/render_config.h"
#include "scheduler/render_scene.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

namespace tessera {
namespace {

TEST(AccelConfig, AcceptsTheThreeLayoutsAndDefaultsToTheFastest) {
  EXPECT_EQ(RenderConfig().accel, kDefaultAccel);
  for (const char* name : {"bvh2", "bvh4", "bvh8"}) {
    RenderConfig c;
    c.set("accel", name);
    EXPECT_EQ(accel_type_name(c.accel), name);
    EXPECT_EQ(c.to_json()["accel"], name);
    EXPECT_EQ(RenderConfig::from_json(c.to_json()).accel, c.accel);
  }
}

TEST(AccelConfig, RejectsOtherValuesNamingTheKey) {
  for (const nlohmann::json& bad : {nlohmann::json("bvh16"), nlohmann::json("BVH8"), nlohmann::json(8), nlohmann::json(nullptr)}) {
    RenderConfig c;
    try {
      c.set("accel", bad);
      FAIL() << "accepted " << bad.dump();
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "config.accel") << bad.dump();
      EXPECT_NE(std::string(e.what()).find("bvh8"), std::string::npos) << e.what();
    }
  }
}

TEST(AccelConfig, StatsReportTheLayoutUsed) {
  const Scene scene = test::furnace_box(vec3(0.5f), vec3(0.5f)).load();
  RenderConfig cfg;
  cfg.width = cfg.height = 8;
  cfg.spp = {1, 1};
  cfg.max_depth = 2;
  ArenaPool pool;
  for (AccelType t : {AccelType::Bvh2, AccelType::Bvh4, AccelType::Bvh8}) {
    cfg.accel = t;
    const RenderResult r = render_scene(pool, scene, cfg);
    const nlohmann::json j = r.stats.to_json();
    EXPECT_EQ(j["accel"], accel_type_name(t));
    EXPECT_FALSE(j["accel_isa"].get<std::string>().empty());
    EXPECT_GT(j["accel_bytes_per_triangle"].get<double>(), 0.0);
    EXPECT_GT(j["accel_nodes"]["total"].get<size_t>(), 0u);
    EXPECT_GE(j["accel_build_seconds"].get<double>(), 0.0);
  }
}

}  // namespace
}  // namespace tessera
