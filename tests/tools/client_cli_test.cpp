// The real `tessera submit` and `tessera jobs` against the real server in
// process: a named scene waited for and its image downloaded (the very bytes
// the server serves), inline .gltf (packed) and .glb scenes, a batch file,
// the job listing, and the exit codes: 2 with one line for bad flags, bad
// config and requests the server refuses, 1 for an unreachable server.
#include "support/cli_run.h"
#include "support/server_fixture.h"
#include "support/temp_dir.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>

namespace tessera::test {
namespace {

namespace fs = std::filesystem;

class ClientCli : public ::testing::Test {
 protected:
  [[nodiscard]] std::string url() const { return "http://127.0.0.1:" + std::to_string(server_.port()); }
  [[nodiscard]] std::string path(const std::string& name) const { return (dir_ / name).string(); }
  /// `tessera ARGS --server URL` (args already shell-quoted where needed).
  CliOutcome run(const std::string& args, const std::string& prefix = "") const {
    return run_tessera_logged(dir_, args + " --server " + url(), prefix);
  }
  static std::string tiny_flags() { return " --set width=16 --set height=16 --set spp=2 --set max_depth=2"; }

  /// The id in "job j… done" (empty when absent).
  static std::string done_id(const std::string& out) {
    std::smatch m;
    return std::regex_search(out, m, std::regex("job (j[0-9a-f]+) done")) ? std::string(m[1]) : "";
  }

  TestServer server_;
  TempDir tmp_{"tessera-client-test"};
  const fs::path& dir_ = tmp_.path();
};

TEST_F(ClientCli, SubmitANamedSceneWaitAndDownloadTheJobsExr) {
  const CliOutcome r = run("submit cornell-bunny --wait -o " + shell_quote(path("out.exr")) + tiny_flags());
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const std::string id = done_id(r.out);
  ASSERT_FALSE(id.empty()) << r.out;
  EXPECT_NE(r.out.find("wrote " + path("out.exr")), std::string::npos) << r.out;
  // Not a terminal: plain progress lines, no carriage returns.
  EXPECT_EQ(r.out.find('\r'), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(id + "  done  ["), std::string::npos) << r.out;

  auto c = server_.client();
  auto img = c.Get(("/v1/jobs/" + id + "/image.exr").c_str());
  ASSERT_TRUE(img);
  ASSERT_EQ(img->status, 200);
  EXPECT_EQ(slurp(path("out.exr")), img->body);
  const nlohmann::json st = json_of(c.Get(("/v1/jobs/" + id).c_str()));
  EXPECT_EQ(st["scene"], "cornell-bunny");
  EXPECT_EQ(st["stats"]["config"]["width"], 16);
  EXPECT_EQ(st["stats"]["config"]["spp"], nlohmann::json({2, 1}));
  const RgbImage decoded = decode(slurp(path("out.exr")));
  EXPECT_EQ(decoded.width, 16);
}

TEST_F(ClientCli, SubmitWritesAPngWhenAskedAndPrintsTheIdWithoutWait) {
  CliOutcome r = run("submit cornell-bunny -o " + shell_quote(path("out.png")) + tiny_flags());
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(slurp(path("out.png")).substr(1, 3), "PNG");

  r = run("submit cornell-bunny" + tiny_flags());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string id = r.out.substr(0, r.out.find('\n'));
  EXPECT_TRUE(std::regex_match(r.out, std::regex("j[0-9a-f]+\n"))) << r.out;
  EXPECT_EQ(wait_job(server_, id)["state"], "done");
}

TEST_F(ClientCli, JobsListsTheSubmittedJob) {
  const CliOutcome sub = run("submit cornell-bunny --wait --priority 7" + tiny_flags());
  ASSERT_EQ(sub.code, 0) << sub.out << sub.err;
  const std::string id = done_id(sub.out);
  CliOutcome r = run("jobs");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("id"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("created"), std::string::npos) << r.out;
  const size_t line = r.out.find(id);
  ASSERT_NE(line, std::string::npos) << r.out;
  const std::string row = r.out.substr(line, r.out.find('\n', line) - line);
  // id, state, progress, scene, size, priority, created (a date and a time).
  const std::regex cells(id + "  +done  +100%  +cornell-bunny  +16×16  +7  +\\d{4}-\\d\\d-\\d\\d \\d\\d:\\d\\d:\\d\\d");
  EXPECT_TRUE(std::regex_match(row, cells)) << row;

  r = run("jobs --state queued");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.out.find(id), std::string::npos) << r.out;
}

TEST_F(ClientCli, InlineGltfIsPackedAndGlbIsSentAsIs) {
  // cornell-bunny.gltf keeps its mesh in cornell-bunny.bin beside it.
  CliOutcome r = run("submit " + shell_quote(source_path("scenes/cornell-bunny.gltf")) + " --wait" + tiny_flags());
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(wait_job(server_, done_id(r.out))["scene"], "inline glTF");

  const std::vector<uint8_t> glb = furnace_box(vec3(0.5f), vec3(0.5f)).glb();
  std::ofstream(path("box.glb"), std::ios::binary).write(reinterpret_cast<const char*>(glb.data()), std::streamsize(glb.size()));
  r = run("submit " + shell_quote(path("box.glb")) + " --wait" + tiny_flags());
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(wait_job(server_, done_id(r.out))["scene"], "inline GLB");

  // A buffer outside the scene's folder is not read, let alone sent.
  nlohmann::json doc = nlohmann::json::parse(slurp(source_path("scenes/cornell-bunny.gltf")));
  doc["buffers"][0]["uri"] = "../secret.bin";
  fs::create_directories(dir_ / "scene");
  std::ofstream(path("secret.bin")) << "not for the server";
  std::ofstream(path("scene/out.gltf")) << doc.dump();
  r = run("submit " + shell_quote(path("scene/out.gltf")) + tiny_flags());
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("buffers[0].uri"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("leaves the folder"), std::string::npos) << r.err;
}

TEST_F(ClientCli, ABatchFileIsPostedAsWrittenAndItsSummaryPrinted) {
  // The axes in the file's order (not sorted: threads first), the last fastest.
  const std::string batch = R"({"scene": {"name": "cornell-bunny"},
      "config": {"width": 16, "height": 16, "spp": [2, 1], "max_depth": 2},
      "sweep": {"threads": [1, 2], "sampler": ["sobol-owen", "independent"]}})";
  std::ofstream(path("batch.json")) << batch;
  const CliOutcome r = run("submit " + shell_quote(path("batch.json")) + " --wait");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("4/4 jobs finished"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("speed-up"), std::string::npos) << r.out;
  const std::regex rows("0  cornell-bunny .* 1 +sobol-owen .*\n1  cornell-bunny .* 1 +independent .*\n"
                        "2  cornell-bunny .* 2 +sobol-owen .*\n3  cornell-bunny .* 2 +independent ");
  EXPECT_TRUE(std::regex_search(r.out, rows)) << r.out;
}

TEST_F(ClientCli, TheServerComesFromTheEnvironmentWhenNoFlagNamesIt) {
  const std::string env = "TESSERA_SERVER=" + shell_quote(url()) + " ";
  const CliOutcome r = run_tessera_logged(dir_, "submit cornell-bunny --wait" + tiny_flags(), env);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_FALSE(done_id(r.out).empty()) << r.out;
}

/// Exit code 2 and exactly one line on stderr containing every needle.
void expect_one_line(const CliOutcome& r, int code, std::initializer_list<std::string> needles) {
  EXPECT_EQ(r.code, code) << r.out << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "'" << r.err << "' lacks '" << n << "'";
}

TEST_F(ClientCli, BadFlagsAndBadConfigExitTwoWithOneLine) {
  expect_one_line(run("submit cornell-bunny --bogus"), 2, {"unknown option '--bogus'", "tessera submit --help"});
  expect_one_line(run("jobs --limit 0"), 2, {"--limit"});
  expect_one_line(run("jobs --state sleeping"), 2, {"--state", "sleeping"});
  expect_one_line(run("submit"), 2, {"missing SCENE"});
  expect_one_line(run("submit cornell-bunny -o " + shell_quote(path("x.jpg"))), 2, {"-o", ".exr or .png"});
  expect_one_line(run("submit ../etc"), 2, {"neither a scene name"});
  // The config is checked here, with render's parser, before any request.
  const CliOutcome bad = run_tessera_logged(dir_, "submit cornell-bunny --set width=0 --server http://127.0.0.1:1");
  expect_one_line(bad, 2, {"config.width", "got 0"});
  expect_one_line(run_tessera_logged(dir_, "jobs --server ftp://x"), 2, {"--server", "http://HOST[:PORT]"});
}

TEST_F(ClientCli, ARefusedRequestExitsTwoWithTheServersMessage) {
  expect_one_line(run("submit no-such-scene" + tiny_flags()), 2, {"no-such-scene", "HTTP 404", url()});
  expect_one_line(run("submit cornell-bunny --set width=4096 --set height=4096"), 2, {"HTTP 422", "limit_exceeded"});
}

TEST_F(ClientCli, AnUnreachableServerExitsOneAndSaysSo) {
  // A port nothing listens on: one the kernel picks for a socket, closed again.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len), 0);
  ::close(fd);
  const int port = ntohs(a.sin_port);
  const std::string there = "http://127.0.0.1:" + std::to_string(port);
  for (const std::string& cmd : {"submit cornell-bunny --server " + there, "jobs --server " + there}) {
    const CliOutcome r = run_tessera_logged(dir_, cmd);
    expect_one_line(r, 1, {"cannot reach the server at " + there, "tessera serve"});
  }
}

}  // namespace
}  // namespace tessera::test
