// `tessera render -o`: the extension picks the format (EXR, PNG, JPEG), a
// bad output is refused in one line with exit code 2 before the scene is
// loaded, and the image and the --stats JSON appear together or not at all.
#include "io/exr_io.h"
#include "support/cli_run.h"
#include "support/test_scenes.h"

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace tessera {
namespace {

namespace fs = std::filesystem;

using Outcome = test::CliOutcome;
using test::slurp;

std::string quote(const std::string& s) { return test::shell_quote(s); }

// A render that would take many minutes: an output error that comes back
// within the time the binary takes to start and fail on a busy machine was
// found before rendering.
const std::string kSlowRender = " --set width=2048 --set height=2048 --set spp=[8,8] --set threads=1 ";
const std::string kTinyRender = " --set width=16 --set height=16 --set spp=1 --set threads=1 ";
constexpr double kBeforeRenderSeconds = 15.0;

class RenderOutputCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    root_ = fs::temp_directory_path() /
            ("tessera-output-cli-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(root_ / "out");
    fs::create_directories(root_ / "log");
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(root_ / "out" / "locked", fs::perms::owner_all, ec);
    fs::remove_all(root_, ec);
  }

  /// Runs TESSERA_BINARY with `args`, after `prefix` (a wrapper command).
  Outcome run(const std::string& args, const std::string& prefix = "") const {
    return test::run_tessera_logged(root_ / "log", args, prefix);
  }

  /// Exit code 2, one line on stderr with every needle, quickly, and no file written.
  void expect_refused_before_render(const std::string& args, std::initializer_list<std::string> needles,
                                    const std::string& prefix = "") const {
    const std::vector<std::string> before = listing();
    const Outcome r = run(args, prefix);
    EXPECT_EQ(r.code, 2) << args << "\nstderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\nstderr: " << r.err;
    for (const std::string& n : needles)
      EXPECT_NE(r.err.find(n), std::string::npos) << args << ": '" << r.err << "' lacks '" << n << "'";
    EXPECT_LT(r.seconds, kBeforeRenderSeconds) << args << ": refused only after rendering?";
    EXPECT_EQ(listing(), before) << args << ": wrote something";
  }

  /// Every entry under out/, recursively, for "nothing was left behind".
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(root_ / "out"))
      names.push_back(fs::relative(e.path(), root_ / "out").string());
    std::sort(names.begin(), names.end());
    return names;
  }

  std::string scene() const { return quote(test::source_path("scenes/cornell-bunny.gltf")); }
  std::string path(const std::string& name) const { return (root_ / "out" / name).string(); }

  fs::path root_;
};

struct Png {
  std::string format, description;
  int width = 0, height = 0, channels = 0;
  OIIO::TypeDesc type;
  std::vector<uint8_t> codes;
};

Png decode(const std::string& file) {
  Png p;
  auto in = OIIO::ImageInput::open(file);
  EXPECT_TRUE(in) << file << ": " << OIIO::geterror();
  if (!in) return p;
  const OIIO::ImageSpec& spec = in->spec();
  p.format = in->format_name();
  p.description = spec.get_string_attribute("ImageDescription");
  p.width = spec.width;
  p.height = spec.height;
  p.channels = spec.nchannels;
  p.type = spec.format;
  p.codes.resize(size_t(p.width) * p.height * p.channels);
  EXPECT_TRUE(in->read_image(0, 0, 0, p.channels, OIIO::TypeDesc::UINT8, p.codes.data()));
  in->close();
  return p;
}

double srgb(double v) { return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055; }

TEST_F(RenderOutputCliTest, PngIsTheExrThroughExposureClampAndSrgb) {
  const std::string exr = path("c.exr"), png = path("c.png");
  Outcome r = run("render " + scene() + kTinyRender + "-o " + quote(exr));
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("render " + scene() + kTinyRender + "--exposure 1 -o " + quote(png));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + png), std::string::npos) << r.out;

  const RgbImage linear = read_image(exr);
  const Png p = decode(png);
  EXPECT_EQ(p.format, "png");
  EXPECT_EQ(p.type, OIIO::TypeDesc::UINT8);
  EXPECT_EQ(p.channels, 3);
  EXPECT_EQ(p.width, 16);
  EXPECT_EQ(p.height, 16);
  EXPECT_EQ(p.description.rfind("tessera: 16x16, 1 spp", 0), 0u) << p.description;
  ASSERT_EQ(p.codes.size(), linear.rgb.size());
  size_t lit = 0;
  for (size_t i = 0; i < p.codes.size(); ++i) {
    const double expected = 255.0 * srgb(std::clamp(2.0 * double(linear.rgb[i]), 0.0, 1.0));
    // The binary rounds in float: a value on a .5 boundary may go either way.
    ASSERT_NEAR(double(p.codes[i]), expected, 0.5 + 1e-3) << "at " << i << ", linear " << linear.rgb[i];
    lit += p.codes[i] > 0;
  }
  EXPECT_GT(lit, p.codes.size() / 2) << "the Cornell box is lit";

  // The EXR is still the linear float image with its header.
  auto in = OIIO::ImageInput::open(exr);
  ASSERT_TRUE(in);
  EXPECT_EQ(std::string(in->format_name()), "openexr");
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::FLOAT);
  EXPECT_GT(in->spec().get_float_attribute("tessera:render_seconds", -1.0f), 0.0f);
}

// half_float: every channel of the EXR is stored as HALF, and each value is
// the float render's value rounded to the nearest half (the render itself
// is deterministic, so the float run is the same image before rounding).
TEST_F(RenderOutputCliTest, HalfFloatStoresEveryChannelAsTheFloatRenderRoundedToHalf) {
  const std::string full = path("full.exr"), half = path("half.exr");
  // A small closed box that emits and reflects: noisy values, few of them exact halves.
  const std::string box = (root_ / "box.gltf").string();
  test::furnace_box(vec3(0.5f), vec3(0.5f)).write(box);
  Outcome r = run("render " + quote(box) + kTinyRender + "-o " + quote(full));
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("render " + quote(box) + kTinyRender + "--set half_float=true -o " + quote(half));
  ASSERT_EQ(r.code, 0) << r.err;

  auto read_all = [](const std::string& file, OIIO::ImageSpec& spec) {
    auto in = OIIO::ImageInput::open(file);
    EXPECT_TRUE(in) << file << ": " << OIIO::geterror();
    std::vector<float> v;
    if (!in) return v;
    spec = in->spec();
    v.resize(size_t(spec.width) * spec.height * spec.nchannels);
    EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, v.data()));
    return v;
  };
  OIIO::ImageSpec fs_spec, hs_spec;
  const std::vector<float> f = read_all(full, fs_spec), h = read_all(half, hs_spec);
  EXPECT_EQ(fs_spec.format, OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(hs_spec.format, OIIO::TypeDesc::HALF);
  ASSERT_EQ(hs_spec.nchannels, fs_spec.nchannels);
  EXPECT_GE(hs_spec.nchannels, 4);  // R, G, B, A
  for (int c = 0; c < hs_spec.nchannels; ++c)
    EXPECT_EQ(hs_spec.channelformat(c), OIIO::TypeDesc::HALF) << hs_spec.channelnames[c];
  // The stats still ride along in the header.
  EXPECT_GT(hs_spec.get_float_attribute("tessera:render_seconds", -1.0f), 0.0f);
  ASSERT_EQ(h.size(), f.size());
  size_t differ = 0, not_exact_half = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    const float rounded = float(Imath::half(f[i]));
    differ += std::memcmp(&rounded, &h[i], sizeof(float)) != 0;
    not_exact_half += float(Imath::half(f[i])) != f[i];
  }
  EXPECT_EQ(differ, 0u) << "of " << f.size() << " values";
  EXPECT_GT(not_exact_half, f.size() / 4) << "the float render has values half cannot hold";
}

TEST_F(RenderOutputCliTest, JpegAndTheAcesCurve) {
  for (const std::string name : {"a.jpg", "b.JPEG", "c.png"}) {
    const Outcome r = run("render " + scene() + kTinyRender + "--tonemap aces --exposure -0.5 -o " + quote(path(name)));
    ASSERT_EQ(r.code, 0) << name << ": " << r.err;
    const Png p = decode(path(name));
    EXPECT_EQ(p.format, name == "c.png" ? "png" : "jpeg");
    EXPECT_EQ(p.channels, 3);
    EXPECT_EQ(p.type, OIIO::TypeDesc::UINT8);
    EXPECT_NE(p.description.find("tessera:"), std::string::npos) << p.description;
  }
  EXPECT_EQ(listing(), (std::vector<std::string>{"a.jpg", "b.JPEG", "c.png"}));
}

TEST_F(RenderOutputCliTest, AnUnknownExtensionIsRefusedBeforeRendering) {
  const std::string accepted = ".exr, .png, .jpg or .jpeg";
  for (const std::string name : {"out.tif", "out.exr.bak", "out", "out.PNG.txt"})
    expect_refused_before_render("render " + scene() + kSlowRender + "-o " + quote(path(name)),
                                 {"-o", "'" + path(name) + "'", accepted});
  // Before the scene is even read: a missing scene is not what is reported.
  expect_refused_before_render("render " + quote(path("missing.gltf")) + " -o " + quote(path("x.tif")), {"-o", accepted});
}

TEST_F(RenderOutputCliTest, AnUnwritableOutputIsRefusedBeforeRendering) {
  const std::string cmd = "render " + scene() + kSlowRender;
  expect_refused_before_render(cmd + "-o " + quote(path("no/such/folder/x.png")), {"-o", "does not exist"});
  fs::create_directories(path("adir.exr"));
  expect_refused_before_render(cmd + "-o " + quote(path("adir.exr")), {"-o", "is a directory"});
  std::ofstream(path("file")) << "x";
  expect_refused_before_render(cmd + "-o " + quote(path("file") + "/x.exr"), {"-o", "is not a directory"});

  // A folder without write permission. Root writes anywhere, so as root the
  // binary runs as nobody (setpriv); the scene and the binary are world-readable.
  fs::create_directories(path("locked"));
  fs::permissions(path("locked"), fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                      fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  std::string prefix;
  if (::geteuid() == 0) {
    if (std::system("setpriv --version >/dev/null 2>&1") != 0) GTEST_SKIP() << "root without setpriv";
    prefix = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
  }
  expect_refused_before_render(cmd + "-o " + quote(path("locked/x.exr")), {"-o", "not writable"}, prefix);
  fs::create_directories(path("open"));
  fs::permissions(path("open"), fs::perms::all);
  expect_refused_before_render(cmd + "-o " + quote(path("open/x.exr")) + " --stats " + quote(path("locked/s.json")),
                               {"--stats", "not writable"}, prefix);
}

TEST_F(RenderOutputCliTest, BadStatsAndDisplayOptionsAreRefusedBeforeRendering) {
  const std::string cmd = "render " + scene() + kSlowRender + "-o " + quote(path("x.png"));
  fs::create_directories(path("stats-dir"));
  expect_refused_before_render(cmd + " --stats " + quote(path("stats-dir")), {"--stats", "is a directory"});
  expect_refused_before_render(cmd + " --stats " + quote(path("missing/s.json")), {"--stats", "does not exist"});
  expect_refused_before_render(cmd + " --stats " + quote(path("./x.png")), {"--stats", "also the image"});
  expect_refused_before_render(cmd + " --tonemap reinhard", {"--tonemap", "\"clamp\" or \"aces\"", "reinhard"});
  expect_refused_before_render(cmd + " --exposure bright", {"--exposure", "bright"});
  expect_refused_before_render(cmd + " --exposure 65", {"--exposure", "[-64, 64]"});
  expect_refused_before_render(cmd + " --exposure", {"--exposure needs a value"});
  expect_refused_before_render("render " + scene() + kSlowRender + "-o " + quote(path("x.exr")) + " --tonemap aces",
                               {"--tonemap", ".png", "linear"});
}

/// Runs with the file size limited to `bytes` and SIGXFSZ ignored, so a
/// write past the limit fails (EFBIG) the way a full disk does.
std::string size_limited(size_t bytes) {
  return "trap '' XFSZ; prlimit --fsize=" + std::to_string(bytes) + " ";
}

TEST_F(RenderOutputCliTest, AFailedStatsWriteLeavesNoOutputAndNoTemporary) {
  if (std::system("prlimit --version >/dev/null 2>&1") != 0) GTEST_SKIP() << "no prlimit";
  const std::string png = path("img.png"), stats = path("s.json");
  const std::string cmd = "render " + scene() + " --set width=8 --set height=8 --set spp=1 -o " + quote(png) +
                          " --stats " + quote(stats);
  // Calibrate: the stats JSON is several times the size of an 8x8 PNG.
  ASSERT_EQ(run(cmd).code, 0);
  const size_t png_size = fs::file_size(png), stats_size = fs::file_size(stats);
  ASSERT_LT(png_size * 2, stats_size) << "this test needs the PNG smaller than the stats";
  const std::string new_png = slurp(png);

  // Old files in place; one more name for each, to see they are not written over.
  std::ofstream(png, std::ios::trunc) << "old image";
  std::ofstream(stats, std::ios::trunc) << "old stats";
  fs::create_hard_link(png, path("old-image-link"));
  fs::create_hard_link(stats, path("old-stats-link"));

  // The PNG fits under the limit, the stats do not: the render completes,
  // writing the stats fails, and neither target changes.
  const Outcome r = run(cmd, size_limited((png_size + stats_size) / 2));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find(stats), std::string::npos) << r.err;
  EXPECT_EQ(slurp(png), "old image");
  EXPECT_EQ(slurp(stats), "old stats");
  EXPECT_EQ(listing(), (std::vector<std::string>{"img.png", "old-image-link", "old-stats-link", "s.json"}))
      << "a temporary was left behind";

  // The image failing first: the same.
  const Outcome r2 = run(cmd, size_limited(png_size / 2));
  EXPECT_EQ(r2.code, 1) << r2.err;
  EXPECT_EQ(slurp(png), "old image");
  EXPECT_EQ(slurp(stats), "old stats");
  EXPECT_EQ(listing().size(), 4u);

  // Without the limit both are replaced; the old files' other names still
  // hold the old bytes, so the targets were renamed in, not rewritten.
  ASSERT_EQ(run(cmd).code, 0);
  EXPECT_EQ(slurp(png).substr(1, 3), "PNG");
  EXPECT_EQ(nlohmann::json::parse(slurp(stats))["config"]["width"], 8);
  EXPECT_EQ(slurp(path("old-image-link")), "old image");
  EXPECT_EQ(slurp(path("old-stats-link")), "old stats");
  EXPECT_EQ(listing().size(), 4u);
}

TEST_F(RenderOutputCliTest, HelpNamesTheFormatsAndOptions) {
  const Outcome r = run("render --help");
  EXPECT_EQ(r.code, 0);
  for (const char* s : {".exr", ".png", ".jpg", "--exposure", "--tonemap", "clamp", "aces", "--stats"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

}  // namespace
}  // namespace tessera
