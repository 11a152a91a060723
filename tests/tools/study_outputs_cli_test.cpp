// converge, scale and bench check their output files (--csv, --layout-csv,
// --plot, --out, --save-rays) before any work, as render does: exit code 2
// naming the option, at once, and no file written.
#include "support/cli_run.h"
#include "support/temp_dir.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace tessera {
namespace {

namespace fs = std::filesystem;

std::string quote(const std::string& s) { return test::shell_quote(s); }

// Minutes of work, were the outputs not checked first.
const std::string kSlow = " --set width=2048 --set height=2048 --set spp=[8,8] --set threads=1 ";
constexpr double kBeforeWorkSeconds = 15.0;

class StudyOutputsCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_ / "log");
    fs::create_directories(dir_ / "out");
  }

  void expect_refused_before_work(const std::string& args, std::initializer_list<std::string> needles) const {
    const test::CliOutcome r = test::run_tessera_logged(dir_ / "log", args, "timeout 40 ");
    EXPECT_EQ(r.code, 2) << args << "\nstderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\nstderr: " << r.err;
    for (const std::string& n : needles)
      EXPECT_NE(r.err.find(n), std::string::npos) << args << ": '" << r.err << "' lacks '" << n << "'";
    EXPECT_LT(r.seconds, kBeforeWorkSeconds) << args << ": refused only after the work?";
    EXPECT_TRUE(fs::is_empty(dir_ / "out")) << args << ": wrote something";
  }

  std::string out(const std::string& name) const { return quote((dir_ / "out" / name).string()); }
  std::string scene() const { return quote(test::source_path("scenes/cornell-bunny.gltf")); }

  test::TempDir dir_{"tessera-study-outputs-cli-test"};
};

TEST_F(StudyOutputsCliTest, ScaleChecksEveryOutputFirst) {
  const std::string cmd = "scale " + scene() + kSlow + "--threads 1";
  expect_refused_before_work(cmd + " --csv " + out("no/such/s.csv"), {"--csv", "does not exist"});
  // A good --csv with a bad --layout-csv: neither is written.
  expect_refused_before_work(cmd + " --csv " + out("s.csv") + " --tile-sizes 8 --layout-csv " + out("none/l.csv"),
                             {"--layout-csv", "does not exist"});
  fs::create_directories(dir_ / "plot.png");
  expect_refused_before_work(cmd + " --plot " + quote((dir_ / "plot.png").string()), {"--plot", "is a directory"});
}

TEST_F(StudyOutputsCliTest, ConvergeChecksItsOutputsFirst) {
  // Before the reference is read, too: a missing one is not what is reported.
  const std::string cmd = "converge " + scene() + kSlow + "--reference " + out("missing.exr");
  expect_refused_before_work(cmd + " --csv " + out("no/such/c.csv"), {"--csv", "does not exist"});
  expect_refused_before_work(cmd + " --plot " + out("no/such/c.png"), {"--plot", "does not exist"});
  expect_refused_before_work(cmd + " --csv " + out("c.csv") + " --equal-error-csv " + out("no/such/e.csv"),
                             {"--equal-error-csv", "does not exist"});
  expect_refused_before_work(cmd + " --csv " + out("c.csv") + " --equal-error-csv " + out("c.csv"),
                             {"--equal-error-csv", "the same file as --csv"});
}

TEST_F(StudyOutputsCliTest, BenchChecksItsOutputsFirst) {
  expect_refused_before_work("bench render " + scene() + kSlow + "--out " + out("no/such/b.json"),
                             {"--out", "does not exist"});
  expect_refused_before_work("bench traverse " + scene() + " --count 100000000 --save-rays " + out("none/r.bin"),
                             {"--save-rays", "does not exist"});
}

}  // namespace
}  // namespace tessera
