// `tessera bench limit` end to end on a tiny render: it replays exactly the
// rays the render traced (their counts equal the render's own counters, kind
// by kind), times them through Embree and the render's accel, and splits the
// render's time; a config it cannot replay is named (exit 2); --scenes runs
// the benchmark scene list.
#include "support/cli_run.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace tessera {
namespace {

using test::CliRun;
using test::run_tessera;

TEST(BenchLimitCli, ReplaysTheRenderRaysAndSplitsItsTime) {
  const std::string scene = test::source_path("scenes/cornell-bunny.gltf");
  const CliRun r = run_tessera("bench limit " + scene + " --set width=40 --set height=30 --set spp=2 --set max_depth=4 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["recorded_rays_equal_the_render"], true) << j.dump(2);
  EXPECT_EQ(j["rays"]["camera"], 40 * 30 * 2);  // spp 2 is [2, 1]: two per pixel
  EXPECT_GT(j["rays"]["bounce"].get<int>(), 0);
  EXPECT_GT(j["rays"]["shadow"].get<int>(), 0);
  // Embree and the watertight test agree on nearly every ray (they round differently).
  const double hits_e = j["hits"]["embree"], hits_t = j["hits"]["tessera"];
  EXPECT_NEAR(hits_e, hits_t, 1e-3 * hits_t + 2.0);
  EXPECT_GT(hits_t, double(j["rays"]["camera"].get<int>()) / 2);  // the box is closed: camera rays hit
  for (const char* k : {"embree_seconds", "tessera_trace_seconds"}) EXPECT_GT(j[k]["total"].get<double>(), 0.0) << k;
  EXPECT_GT(j["render_seconds"].get<double>(), 0.0);
  EXPECT_NEAR(j["ratio"].get<double>(), j["render_seconds"].get<double>() / j["embree_seconds"]["total"].get<double>(), 1e-9);
  EXPECT_NEAR(j["traversal_share"].get<double>() + j["rest_share"].get<double>(), 1.0, 1e-12);
  EXPECT_FALSE(j["cpu"].get<std::string>().empty());

  const CliRun table = run_tessera("bench limit " + scene + " --set width=16 --set height=16 --set spp=1");
  ASSERT_EQ(table.code, 0) << table.out;
  EXPECT_NE(table.out.find("x Embree's time for its rays"), std::string::npos) << table.out;
}

TEST(BenchLimitCli, AProgressiveConfigIsNamed) {
  const std::string scene = test::source_path("scenes/cornell-bunny.gltf");
  const CliRun r = run_tessera("bench limit " + scene + " --set time_limit_s=1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("config.time_limit_s"), std::string::npos) << r.out;
}

// --scenes runs each benchmark scene at its own setup (here shrunk by
// --set): the open scene's 4x4 strata and depth 5 come from the scene list.
TEST(BenchLimitCli, ScenesRunEachBenchmarkSceneAtItsSetup) {
  const CliRun r = run_tessera("bench limit --scenes open-bunny,open-bunny-glass --set width=24 --set height=16 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["scenes"].size(), 2u);
  EXPECT_EQ(j["scenes"][0]["bench_scene"], "open-bunny");
  EXPECT_EQ(j["scenes"][1]["bench_scene"], "open-bunny-glass");
  for (const auto& s : j["scenes"]) {
    EXPECT_EQ(s["result"]["rays"]["camera"], 24 * 16 * 16) << s.dump();
    EXPECT_EQ(s["result"]["config"]["max_depth"], 5);
    EXPECT_EQ(s["result"]["recorded_rays_equal_the_render"], true);
  }
  const CliRun render = run_tessera("bench render --scenes open-bunny --accel bvh8 --set width=16 --set height=12 --json");
  ASSERT_EQ(render.code, 0) << render.out;
  EXPECT_EQ(nlohmann::json::parse(render.out)["scenes"][0]["bench_scene"], "open-bunny");

  const CliRun bad = run_tessera("bench limit --scenes open-bunny,nowhere");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("nowhere"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("open-bunny-metal"), std::string::npos) << bad.out;  // the names it knows
}

}  // namespace
}  // namespace tessera
