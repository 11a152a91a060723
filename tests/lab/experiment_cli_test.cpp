// The `tessera converge`, `tessera scale` and `render --reference` commands
// end to end through the binary, on a tiny cornell-bunny.
#include "io/exr_io.h"
#include "lab/convergence_study.h"
#include "support/cli_run.h"
#include "support/image_error.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace tessera {
namespace {
namespace fs = std::filesystem;

using test::CliRun;
using test::run_tessera;

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

class ExperimentCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("tessera-exp-cli-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    // A reference for a 24x24, depth-2 render: 256 stratified samples.
    const CliRun r = run_tessera(scene() + " -o " + (dir_ / "ref.exr").string() + " " + kSmall + " --set spp=[16,16] --quiet");
    ASSERT_EQ(r.code, 0) << r.out;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string scene() { return "render " + test::source_path("scenes/cornell-bunny.gltf"); }
  static std::string scene_path() { return test::source_path("scenes/cornell-bunny.gltf"); }

  static constexpr const char* kSmall = "--set width=24 --set height=24 --set max_depth=2 --set tile_size=8";
  static fs::path dir_;
};
fs::path ExperimentCli::dir_;

TEST_F(ExperimentCli, ConvergeWritesDoublingRowsWithFallingError) {
  const fs::path csv = dir_ / "conv.csv";
  const fs::path png = dir_ / "conv.png";
  const CliRun r = run_tessera("converge " + scene_path() + " --reference " + (dir_ / "ref.exr").string() + " " + kSmall +
                    " --samplers independent,halton-owen --max-seconds 60 --max-spp 64 --seeds 2 --seed-spp 4 --csv " +
                    csv.string() + " --plot " + png.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("slope vs seconds"), std::string::npos) << r.out;
  const auto rows = read_csv(csv);
  ASSERT_GE(rows.size(), 5u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"sampler", "spp", "seeds", "seconds", "mse", "relmse", "est_relmse",
                                               "efficiency"}));
  for (const std::string sampler : {"independent", "halton-owen"}) {
    std::vector<std::vector<std::string>> mine;
    for (const auto& row : rows)
      if (row[0] == sampler) mine.push_back(row);
    ASSERT_GE(mine.size(), 3u) << sampler;
    for (size_t i = 0; i < mine.size(); ++i) {
      EXPECT_EQ(std::stoull(mine[i][1]), 1ull << i) << sampler;  // spp 1, 2, 4 ...
      EXPECT_EQ(std::stoi(mine[i][2]), std::stoull(mine[i][1]) <= 4 ? 2 : 1) << sampler;
      const double relmse = std::stod(mine[i][5]), seconds = std::stod(mine[i][3]);
      EXPECT_NEAR(std::stod(mine[i][7]), 1.0 / (relmse * seconds), 1e-4 / (relmse * seconds));
    }
    EXPECT_TRUE(mine[0][6].empty()) << "1 spp has no variance estimate";
    EXPECT_LT(std::stod(mine.back()[5]), 0.5 * std::stod(mine[0][5])) << sampler;
  }
  if (fs::exists(png)) {
    std::ifstream f(png, std::ios::binary);
    char magic[4] = {};
    f.read(magic, 4);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  } else {
    EXPECT_NE(r.out.find("note: no plot"), std::string::npos) << r.out;
  }
}

// --max-seconds bounds the whole process: the command counts from the
// process's start time, so start-up (0.9-1.8 s here, two executables' dynamic
// linking) and loading are inside it, and its passes end 0.1 s early for the
// tables, the CSV and the exit (0.02-0.05 s measured on a loaded 2-core
// machine). What the allowance covers: those taking longer than the reserve,
// a pass cancelled within one 8x8 tile, and each sampler's first 1-spp pass,
// which runs whatever is left (milliseconds at 24x24). Measured: 2.87-2.89 s
// for a 3 s budget.
TEST_F(ExperimentCli, ConvergeEndsWithinItsWallTimeBudgetWithARowPerSampler) {
  constexpr double kBudget = 3.0, kAllowance = 0.5;
  const fs::path csv = dir_ / "budget.csv";
  const test::CliOutcome r = test::run_tessera_logged(
      dir_, "converge " + scene_path() + " --reference " + (dir_ / "ref.exr").string() + " " + kSmall +
                " --max-seconds " + std::to_string(kBudget) + " --csv " + csv.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LE(r.seconds, kBudget + kAllowance) << r.out;
  const auto rows = read_csv(csv);
  for (const ConvergenceMethod& m : default_convergence_methods())
    EXPECT_GE(std::count_if(rows.begin(), rows.end(), [&](const auto& row) { return row[0] == method_name(m); }), 1)
        << method_name(m) << "\n" << r.out;
}

TEST_F(ExperimentCli, ConvergeNeedsAMatchingReference) {
  EXPECT_EQ(run_tessera("converge " + scene_path() + " " + kSmall).code, 2);
  const CliRun r = run_tessera("converge " + scene_path() + " --reference " + (dir_ / "ref.exr").string() + " --set width=20 --set height=24");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--reference"), std::string::npos) << r.out;
}

TEST_F(ExperimentCli, ScaleChecksImagesAndWritesTables) {
  const fs::path csv = dir_ / "scale.csv", layouts = dir_ / "layouts.csv";
  const CliRun r = run_tessera("scale " + scene_path() + " " + kSmall + " --set spp=[2,1] --threads 1,2 --project 1,4,16 --csv " +
                    csv.string() + " --tile-sizes 8,12 --tile-orders row-major,spiral --layout-csv " + layouts.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("model check, 2 threads"), std::string::npos) << r.out;
  const auto rows = read_csv(csv);
  ASSERT_EQ(rows.size(), 1u + 2u + 3u * 3u);  // header, 2 measured, 3 projected x 3 sources
  ASSERT_GE(rows[0].size(), 12u);
  EXPECT_EQ(rows[0][0], "source");
  EXPECT_EQ(rows[0][1], "ranks");
  EXPECT_EQ(rows[0][2], "threads");
  EXPECT_EQ(rows[0][10], "identical");
  EXPECT_EQ(rows[1][0], "measured");
  EXPECT_EQ(rows[2][1], "1");  // one process
  EXPECT_EQ(rows[2][2], "2");
  EXPECT_EQ(rows[2][10], "yes");
  const auto lrows = read_csv(layouts);
  ASSERT_EQ(lrows.size(), 5u);
  for (size_t i = 1; i < lrows.size(); ++i) EXPECT_EQ(lrows[i][5], "yes");
}

TEST_F(ExperimentCli, RenderWithReferenceReportsTrueError) {
  const fs::path stats = dir_ / "stats.json";
  const CliRun r = run_tessera(scene() + " -o " + (dir_ / "img.exr").string() + " " + kSmall + " --reference " +
                    (dir_ / "ref.exr").string() + " --stats " + stats.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream f(stats);
  const nlohmann::json j = nlohmann::json::parse(f);
  // The error reported is the one of the image written against the
  // reference file, both read back here (float EXRs).
  const test::TrueError want = test::true_error(read_image((dir_ / "img.exr").string()), read_image((dir_ / "ref.exr").string()));
  ASSERT_GT(want.mse, 0.0);
  EXPECT_NEAR(j["mse"].get<double>(), want.mse, 1e-6 * want.mse);
  EXPECT_NEAR(j["relmse"].get<double>(), want.relmse, 1e-6 * want.relmse);
  EXPECT_EQ(j["relmse_epsilon"].get<double>(), 0.01);
  EXPECT_GT(j["est_relmse"].get<double>(), 0.0);
  EXPECT_GT(j["est_efficiency"].get<double>(), 0.0);
  EXPECT_TRUE(j["flip"].is_number() || (j["flip"].is_null() && !j["flip_note"].get<std::string>().empty())) << j.dump();
  ASSERT_EQ(j["passes"].size(), 1u);
  EXPECT_EQ(j["passes"][0]["spp"], 9);

  const CliRun bad = run_tessera(scene() + " -o " + (dir_ / "img.exr").string() + " --set width=10 --reference " +
                      (dir_ / "ref.exr").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("24x24"), std::string::npos) << bad.out;
}

}  // namespace
}  // namespace tessera
