// The real `tessera` binary: help texts, bad input (exit code 2 and exactly
// one line on stderr naming the problem), and a tiny render whose EXR
// OpenImageIO reads back with the tessera: header attributes, and whose
// --stats JSON has the documented keys.
#include "accel/accel_info.h"
#include "io/exr_io.h"
#include "support/cli_run.h"
#include "support/test_scenes.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace tessera {
namespace {

namespace fs = std::filesystem;

using Outcome = test::CliOutcome;
using test::slurp;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    dir_ = fs::temp_directory_path() / ("tessera-cli-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  static std::string quote(const std::string& s) { return test::shell_quote(s); }

  /// Runs TESSERA_BINARY with `args` (already shell-quoted where needed).
  Outcome run(const std::string& args) const { return test::run_tessera_logged(dir_, args); }

  /// Exit code 2 and exactly one line on stderr containing every needle.
  void expect_usage_error(const std::string& args, std::initializer_list<std::string> needles) const {
    const Outcome r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\nstderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\nstderr: " << r.err;
    EXPECT_EQ(r.err.back(), '\n') << args;
    for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << args << ": '" << r.err << "' lacks '" << n << "'";
  }

  std::string scene() const { return quote(test::source_path("scenes/cornell-bunny.gltf")); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TEST_F(CliTest, HelpTextsExitZero) {
  Outcome r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("render"), std::string::npos) << r.out;
  r = run("render --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--stats"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--set"), std::string::npos) << r.out;
  // No command at all is a usage error, with the help on stderr.
  r = run("");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("usage"), std::string::npos);
}

TEST_F(CliTest, BadInputExitsTwoWithOneLine) {
  const std::string out = " -o " + quote(path("x.exr"));
  expect_usage_error("frobnicate", {"unknown command", "frobnicate"});
  expect_usage_error("render " + scene() + out + " --set no_such_key=1", {"config.no_such_key", "unknown key"});
  expect_usage_error("render " + scene() + out + " --set width=0", {"config.width", "got 0", "[1, 65536]"});
  expect_usage_error("render " + scene() + out + " --set tile_size=0", {"config.tile_size", "got 0"});
  expect_usage_error("render " + scene() + out + " --set spp=[2,0]", {"config.spp[1]", "got 0"});
  expect_usage_error("render " + scene() + out + " --set sampler=sobol", {"config.sampler", "sobol", "halton-owen"});
  expect_usage_error("render " + scene() + out + " --set width", {"--set", "key=JSON", "width"});
  expect_usage_error("render " + scene() + out + " --set =3", {"--set"});
  // Environment maps: missing, not an image, negative texels; the JSON form itself.
  expect_usage_error("render " + scene() + out + " --set " + quote(R"(environment={"image": "no-sky.exr"})"),
                     {"config.environment.image", "no-sky.exr"});
  {
    std::ofstream(path("sky.exr")) << "not an image";
    expect_usage_error("render " + scene() + out + " --set " + quote("environment={\"image\": \"" + path("sky.exr") + "\"}"),
                       {"config.environment.image"});
    write_exr(path("negative.exr"), RgbImage{2, 1, {1.0f, 1.0f, 1.0f, -1.0f, 0.0f, 0.0f}});
    expect_usage_error("render " + scene() + out + " --set " + quote("environment={\"image\": \"" + path("negative.exr") + "\"}"),
                       {"config.environment.image"});
  }
  expect_usage_error("render " + scene() + out + " --set " + quote("environment=[1, -2, 0]"), {"config.environment[1]"});
  expect_usage_error("render " + scene() + out + " --set " + quote(R"(aovs=["albedo", "glow"])"), {"config.aovs[1]", "glow"});
  expect_usage_error("render " + quote(path("missing.gltf")) + out, {path("missing.gltf"), "no such scene file"});
  expect_usage_error("render " + scene(), {"-o"});
  expect_usage_error("render -o " + quote(path("x.exr")), {"scene"});
  expect_usage_error("render " + scene() + out + " --bogus", {"unknown option", "--bogus"});
  expect_usage_error("render " + scene() + out + " --config " + quote(path("nope.json")), {path("nope.json")});
  {
    std::ofstream(path("bad.json")) << "{\"width\": 16,";
    expect_usage_error("render " + scene() + out + " --config " + quote(path("bad.json")), {path("bad.json"), "invalid JSON"});
    std::ofstream(path("wrong.json")) << "{\"max_depth\": \"deep\"}";
    expect_usage_error("render " + scene() + out + " --config " + quote(path("wrong.json")), {"config.max_depth", "\"deep\""});
  }
  {
    // A scene file that is not glTF.
    std::ofstream(path("junk.gltf")) << "not a gltf";
    expect_usage_error("render " + quote(path("junk.gltf")) + out, {path("junk.gltf"), "invalid glTF"});
  }
  EXPECT_FALSE(fs::exists(path("x.exr"))) << "no output for a failed render";
}

TEST_F(CliTest, TinyRenderWritesExrWithAttributesAndStats) {
  const std::string exr = path("tiny.exr"), stats = path("tiny.json");
  const Outcome r = run("render " + scene() + " --set width=16 --set height=16 --set spp=1 -o " + quote(exr) + " --stats " +
                    quote(stats));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "no progress bar when stderr is not a terminal: " << r.err;
  for (const char* s : {"wrote", "Mrays/s", "triangle", "hits"}) EXPECT_NE(r.out.find(s), std::string::npos) << r.out;

  // The pixels, through core's reader.
  const RgbImage img = read_image(exr);
  EXPECT_EQ(img.width, 16);
  EXPECT_EQ(img.height, 16);
  double sum = 0.0;
  for (float v : img.rgb) {
    EXPECT_TRUE(std::isfinite(v));
    sum += v;
  }
  EXPECT_GT(sum, 0.0) << "the Cornell box is lit";

  // The header, through OpenImageIO directly.
  auto in = OIIO::ImageInput::open(exr);
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  ASSERT_EQ(spec.nchannels, 4);  // R, G, B and alpha
  EXPECT_EQ(spec.channelnames[3], "A");
  EXPECT_EQ(spec.alpha_channel, 3);
  EXPECT_EQ(spec.format, OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(spec.get_string_attribute("compression"), "zip");
  EXPECT_GT(spec.get_float_attribute("tessera:render_seconds", -1.0f), 0.0f);
  EXPECT_EQ(spec.get_float_attribute("tessera:threads", -1.0f), 1.0f);
  EXPECT_EQ(spec.get_float_attribute("tessera:tiles", -1.0f), 1.0f);
  const std::string tlas_attr = spec.get_string_attribute("tessera:tlas");
  EXPECT_TRUE(tlas_attr == "on" || tlas_attr == "off") << tlas_attr;
  const nlohmann::json rays = nlohmann::json::parse(spec.get_string_attribute("tessera:rays", "{}"));
  EXPECT_EQ(rays.value("camera", 0), 256);
  const nlohmann::json cfg = nlohmann::json::parse(spec.get_string_attribute("tessera:config", "{}"));
  EXPECT_EQ(cfg.value("width", 0), 16);
  EXPECT_EQ(cfg.value("sampler", ""), "halton-owen");
  in->close();

  // The stats JSON: every documented key, with values that fit this render.
  std::ifstream f(stats);
  const nlohmann::json j = nlohmann::json::parse(f);
  for (const char* k : {"render_seconds", "load_seconds", "build_seconds", "rays", "triangle_tests", "box_tests", "hits",
                        "tlas", "threads", "tiles", "nonfinite_samples", "warnings"})
    EXPECT_TRUE(j.contains(k)) << "stats lack '" << k << "'";
  for (const char* k : {"camera", "bounce", "shadow"}) EXPECT_TRUE(j["rays"].contains(k)) << "rays." << k;
  EXPECT_EQ(j["rays"]["camera"], 256);
  EXPECT_GT(j["rays"]["bounce"].get<uint64_t>(), 0u);
  EXPECT_GT(j["rays"]["shadow"].get<uint64_t>(), 0u);
  EXPECT_GT(j["triangle_tests"].get<uint64_t>(), j["rays"]["camera"].get<uint64_t>());
  EXPECT_GT(j["hits"].get<uint64_t>(), 0u);
  EXPECT_EQ(j["tlas"], tlas_attr);  // tlas "auto" by default: the cost model's choice, and why
  EXPECT_EQ(j["tlas_reason"].get<std::string>().rfind("auto: ", 0), 0u) << j["tlas_reason"];
  EXPECT_EQ(j["accel"], std::string(accel_type_name(kDefaultAccel)));
  EXPECT_GT(j["accel_bytes_per_triangle"].get<double>(), 0.0);
  EXPECT_GT(j["accel_nodes"]["total"].get<uint64_t>(), 0u);
  EXPECT_GE(j["accel_build_seconds"].get<double>(), 0.0);
  EXPECT_EQ(j["threads"], 1);
  EXPECT_EQ(j["tiles"], 1);
  EXPECT_EQ(j["nonfinite_samples"], 0);
  EXPECT_TRUE(j["warnings"].is_array());
  EXPECT_GT(j["load_seconds"].get<double>(), 0.0);
  EXPECT_GE(j["build_seconds"].get<double>(), 0.0);
  EXPECT_EQ(j["config"]["spp"], nlohmann::json::array({1, 1}));
}

TEST_F(CliTest, QuietPrintsNothingAndConfigFileAppliesBeforeSet) {
  const std::string exr = path("q.exr"), stats = path("q.json");
  std::ofstream(path("cfg.json")) << R"({"width": 8, "height": 4, "spp": [1, 1], "tlas": "on", "max_depth": 1})";
  const Outcome r = run("render " + scene() + " --config " + quote(path("cfg.json")) + " --set height=6 --quiet -o " +
                    quote(exr) + " --stats " + quote(stats));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const RgbImage img = read_image(exr);
  EXPECT_EQ(img.width, 8);
  EXPECT_EQ(img.height, 6);
  std::ifstream f(stats);
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["tlas"], "on");
  EXPECT_EQ(j["config"]["max_depth"], 1);
}

}  // namespace
}  // namespace tessera
