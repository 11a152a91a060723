// The files the command line reads (--config, the scene, a batch, a
// --reference) are refused in one line with exit code 2 when they are not
// regular files under the size limit, or hold a key twice: a FIFO returns at
// once instead of waiting for a writer, /dev/zero and huge files are refused
// by size, a directory says it is one. Each run is under `timeout`, so a
// hang fails the test instead of stalling it.
#include "support/cli_run.h"
#include "support/temp_dir.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace tessera {
namespace {

namespace fs = std::filesystem;

std::string quote(const std::string& s) { return test::shell_quote(s); }

constexpr double kPromptSeconds = 15.0;

class InputFilesCliTest : public ::testing::Test {
 protected:
  void SetUp() override { fs::create_directories(dir_ / "log"); }

  /// Exit code 2 within kPromptSeconds, one line on stderr holding every needle.
  void expect_refused(const std::string& args, std::initializer_list<std::string> needles) const {
    const test::CliOutcome r = test::run_tessera_logged(dir_ / "log", args, "timeout 20 ");
    EXPECT_NE(r.code, 124) << args << ": hung until killed";
    EXPECT_EQ(r.code, 2) << args << "\nstderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\nstderr: " << r.err;
    for (const std::string& n : needles)
      EXPECT_NE(r.err.find(n), std::string::npos) << args << ": '" << r.err << "' lacks '" << n << "'";
    EXPECT_LT(r.seconds, kPromptSeconds) << args;
  }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string fifo(const std::string& name) const {
    EXPECT_EQ(::mkfifo(path(name).c_str(), 0600), 0);
    return path(name);
  }
  std::string sparse(const std::string& name, uintmax_t bytes) const {
    std::ofstream(path(name)).close();
    fs::resize_file(path(name), bytes);  // nothing is written
    return path(name);
  }
  std::string render(const std::string& scene) const {
    return "render " + quote(scene) + " -o " + quote(path("out.exr")) + " --set width=8 --set height=8 --set spp=1";
  }
  std::string scene() const { return test::source_path("scenes/cornell-bunny.gltf"); }
  /// A one-triangle scene whose text has `from` replaced by `to`.
  std::string corrupted_gltf(const std::string& name, const std::string& from, const std::string& to) const {
    test::GltfBuilder b;
    b.node(b.mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2}, b.material(vec3(0.5f))));
    std::string text = b.text();
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos);
    text.replace(at, from.size(), to);
    std::ofstream(path(name)) << text;
    return path(name);
  }

  test::TempDir dir_{"tessera-input-files-cli-test"};
};

TEST_F(InputFilesCliTest, AFifoIsRefusedAtOnce) {
  const std::string config = fifo("config.json");
  expect_refused(render(scene()) + " --config " + quote(config), {config, "config file is a FIFO", "regular file"});
  const std::string gltf = fifo("scene.gltf");
  expect_refused(render(gltf), {gltf, "scene file is a FIFO"});
  const std::string glb = fifo("scene.glb");
  expect_refused("submit --server http://127.0.0.1:1 " + quote(glb), {glb, "scene file is a FIFO"});
  expect_refused("submit --server http://127.0.0.1:1 " + quote(gltf), {gltf, "scene file is a FIFO"});
  const std::string batch = fifo("batch.json");
  expect_refused("submit --server http://127.0.0.1:1 " + quote(batch), {batch, "batch file is a FIFO"});
  const std::string ref = fifo("ref.exr");
  expect_refused(render(scene()) + " --reference " + quote(ref), {"--reference", ref, "is a FIFO"});
}

TEST_F(InputFilesCliTest, DevZeroAndHugeFilesAreRefusedBySize) {
  expect_refused(render(scene()) + " --config /dev/zero", {"/dev/zero", "config file is a device"});
  expect_refused(render("/dev/zero"), {"/dev/zero", "scene file is a device"});
  const std::string config = sparse("huge.json", 1ull << 30);
  expect_refused(render(scene()) + " --config " + quote(config), {config, "larger than the limit of 16777216"});
  const std::string gltf = sparse("huge.gltf", (2ull << 30) + 1);
  expect_refused(render(gltf), {gltf, "larger than the limit of 2147483648"});
  expect_refused("submit --server http://127.0.0.1:1 " + quote(gltf), {gltf, "larger than the limit"});
  const std::string batch = sparse("huge-batch.json", 1ull << 30);
  expect_refused("submit --server http://127.0.0.1:1 " + quote(batch), {batch, "larger than the limit"});
}

TEST_F(InputFilesCliTest, ADirectoryIsReportedAsOne) {
  fs::create_directories(path("scene.gltf"));
  fs::create_directories(path("config.json"));
  expect_refused(render(path("scene.gltf")), {path("scene.gltf"), "scene file is a directory"});
  expect_refused(render(scene()) + " --config " + quote(path("config.json")), {"config file is a directory"});
  expect_refused(render(path("missing.gltf")), {path("missing.gltf"), "no such scene file"});
}

TEST_F(InputFilesCliTest, ADuplicateKeyInAConfigIsNamed) {
  std::ofstream(path("twice.json")) << R"({"spp": 1, "width": 8, "spp": 2})";
  expect_refused(render(scene()) + " --config " + quote(path("twice.json")),
                 {path("twice.json"), "duplicate key \"spp\""});
  std::ofstream(path("nested.json")) << R"({"environment": {"image": "a.exr", "image": "b.exr"}})";
  expect_refused(render(scene()) + " --config " + quote(path("nested.json")), {"duplicate key \"environment.image\""});
  std::ofstream(path("big.json")) << R"({"width": 8, "clamp": 1e400})";
  expect_refused(render(scene()) + " --config " + quote(path("big.json")),
                 {path("big.json"), "number 1e400 out of range at \"clamp\""});
  expect_refused(render(scene()) + " --set clamp=1e400", {"--set clamp", "number 1e400 out of range"});
  std::ofstream(path("batch.json")) << R"({"jobs": [{"scene": {"name": "a"}, "scene": {"name": "b"}}]})";
  expect_refused("submit --server http://127.0.0.1:1 " + quote(path("batch.json")), {"duplicate key \"jobs[0].scene\""});
}

TEST_F(InputFilesCliTest, ADuplicateKeyInAGltfIsNamed) {
  const std::string twice = corrupted_gltf("twice.gltf", R"("mesh":0)", R"("mesh":0,"mesh":0)");
  expect_refused(render(twice), {twice, "duplicate key \"nodes[0].mesh\""});
  expect_refused("submit --server http://127.0.0.1:1 " + quote(twice), {twice, "duplicate key \"nodes[0].mesh\""});
}

}  // namespace
}  // namespace tessera
