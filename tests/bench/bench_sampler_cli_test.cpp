// `tessera bench sampler` through the real binary: JSON shape, every sampler
// timed, usage errors exit 2. (Timings themselves are benchmarks, not tests.)
#include "support/cli_run.h"
#include "sampling/sampler_type.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <memory>
#include <set>
#include <string>
#include <sys/wait.h>

namespace tessera {
namespace {

using test::CliRun;
using test::run_tessera;

TEST(BenchSamplerCli, JsonListsEverySamplerWithPositiveTimes) {
  const CliRun r = run_tessera("bench sampler --rounds 1 --spp 2 --dims 6 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  std::set<std::string> names;
  for (const auto& s : j.at("samplers")) {
    names.insert(s.at("sampler").get<std::string>());
    EXPECT_GT(s.at("ns_per_dim_path").get<double>(), 0.0);
    EXPECT_GT(s.at("ns_per_dim_1d").get<double>(), 0.0);
    EXPECT_GT(s.at("ns_per_start").get<double>(), 0.0);
  }
  for (SamplerType t : kAllSamplerTypes) EXPECT_TRUE(names.count(std::string(sampler_type_name(t)))) << sampler_type_name(t);
  EXPECT_TRUE(names.count("halton-owen-pbrt"));
  EXPECT_FALSE(j.contains("render"));
}

TEST(BenchSamplerCli, RenderRatiosAreAgainstIndependent) {
  const CliRun r = run_tessera("bench sampler --rounds 1 --spp 1 --dims 2 --samplers halton-owen,independent --render " +
                    std::string(TESSERA_SOURCE_DIR) + "/scenes/cornell-bunny.gltf --render-rounds 1 --set width=24 " +
                    "--set height=24 --set spp=[1,1] --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("render").at("samplers").size(), 2u);
  for (const auto& s : j.at("render").at("samplers")) {
    EXPECT_GT(s.at("median_render_seconds").get<double>(), 0.0);
    if (s.at("sampler") == "independent") {
      EXPECT_EQ(s.at("ratio_vs_independent").get<double>(), 1.0);
      EXPECT_EQ(s.at("cpu_ratio_vs_independent").get<double>(), 1.0);
    } else {
      EXPECT_GT(s.at("ratio_vs_independent").get<double>(), 0.0);
    }
  }
}

TEST(BenchSamplerCli, UsageErrorsExitTwoWithOneLine) {
  for (const char* args : {"bench sampler --samplers sobol", "bench sampler --rounds 0", "bench sampler --bogus",
                           "bench sampler --dims", "bench sampler --render scenes/cornell-bunny.gltf --set sampler=x"}) {
    const CliRun r = run_tessera(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.out;
    EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << args << ": " << r.out;
  }
}

}  // namespace
}  // namespace tessera
