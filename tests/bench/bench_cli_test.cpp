// `tessera bench` end to end on tiny workloads: the commands run, their JSON
// holds the figures, every accel agrees on the same rays, and bad arguments
// are usage errors (exit 2).
#include "support/cli_run.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace tessera {
namespace {

using test::CliRun;
using test::run_tessera;

TEST(BenchCli, TraverseAgreesAcrossAccelsForEveryRayKind) {
  const std::string scene = test::source_path("scenes/cornell-bunny.gltf");
  for (const char* kind : {"primary", "bounce", "shadow"}) {
    const CliRun r = run_tessera("bench traverse " + scene + " --rays " + kind +
                      " --count 3000 --runs 1 --tlas both --embree off --set width=48 --set height=48 --json");
    ASSERT_EQ(r.code, 0) << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["rays"], kind);
    EXPECT_EQ(j["count"], 3000);
    ASSERT_EQ(j["accels"].size(), 6u);  // 3 layouts × tlas off/on
    for (const auto& a : j["accels"]) {
      EXPECT_GT(a["mrays_per_second"].get<double>(), 0.0);
      EXPECT_EQ(a["disagreement_vs_first"]["hit_miss"], 0) << a.dump();
      EXPECT_EQ(a["disagreement_vs_first"]["t"], 0) << a.dump();
      EXPECT_EQ(a["hits"], j["accels"][0]["hits"]);
    }
    if (std::string(kind) != "shadow") {
      EXPECT_GT(j["accels"][0]["hits"].get<int>(), 1000) << kind;
    }
  }
}

TEST(BenchCli, BuildAndTlasModelReportFigures) {
  const CliRun b = run_tessera("bench build " + test::source_path("scenes/cornell-bunny.gltf") + " --runs 1 --accel bvh8 --json");
  ASSERT_EQ(b.code, 0) << b.out;
  const nlohmann::json jb = nlohmann::json::parse(b.out);
  EXPECT_GT(jb["builds"][0]["one_thread_ms"].get<double>(), 0.0);
  EXPECT_LE(jb["builds"][0]["bytes_per_triangle"].get<double>(), 64.0);
  const CliRun m = run_tessera("bench tlas-model --count 2000 --runs 1 --json");
  ASSERT_EQ(m.code, 0) << m.out;
  const nlohmann::json jm = nlohmann::json::parse(m.out);
  EXPECT_EQ(jm["accels"].size(), 3u);
  EXPECT_GT(jm["accels"][0]["list_box_ns"].get<double>(), 0.0);
}

/// A usage error: exit 2 and one line on stderr naming the problem.
void expect_usage_error(const std::string& args) {
  const CliRun r = run_tessera(args);
  EXPECT_EQ(r.code, 2) << args << ": " << r.out;
  EXPECT_EQ(r.out.rfind("tessera: ", 0), 0u) << args << ": " << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << args << ": " << r.out;
}

TEST(BenchCli, BadArgumentsAreUsageErrors) {
  expect_usage_error("bench");
  expect_usage_error("bench warp");
  expect_usage_error("bench traverse");
  const std::string scene = test::source_path("scenes/cornell-bunny.gltf");
  expect_usage_error("bench traverse " + scene + " --rays sideways");
  expect_usage_error("bench traverse " + scene + " --count 0");
  expect_usage_error("bench traverse " + scene + " --accel bvh3");
  expect_usage_error("bench render --sampler nope");
  expect_usage_error("bench traverse " + scene + " --set accel=bvh16");
  expect_usage_error("bench sampler --bogus");  // the same dispatcher serves `bench sampler`
  const CliRun help = run_tessera("bench --help");
  EXPECT_EQ(help.code, 0);
  for (const char* kind : {"traverse", "build", "render", "tlas-model", "sampler"})
    EXPECT_NE(help.out.find(kind), std::string::npos) << kind;
  EXPECT_EQ(run_tessera("bench sampler --help").code, 0);
}

}  // namespace
}  // namespace tessera
