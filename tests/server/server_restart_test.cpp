// The real `tessera serve` killed with SIGKILL mid-render and started again
// on the same data directory: every accepted job finishes, with the same
// id and the image an uninterrupted render gives, bit for bit.
#include "support/cli_run.h"
#include "support/serve_process.h"
#include "support/server_fixture.h"
#include "support/temp_dir.h"

#include <algorithm>
#include <fstream>
#include <set>

namespace tessera::test {
namespace {

using nlohmann::json;

httplib::Client client_on(int port) {
  httplib::Client c("127.0.0.1", port);
  c.set_connection_timeout(5, 0);
  c.set_read_timeout(60, 0);
  return c;
}

json get_json(httplib::Client& c, const std::string& path) {
  auto r = c.Get(path.c_str());
  return r ? json::parse(r->body, nullptr, false) : json(nullptr);
}

json wait_final(httplib::Client& c, const std::string& id) {
  json st;
  for (int i = 0; i < 12000; ++i) {  // 120 s
    st = get_json(c, "/v1/jobs/" + id);
    const std::string s = st.is_object() ? st.value("state", "") : "";
    if (s == "done" || s == "failed" || s == "cancelled") return st;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return st;
}

std::vector<std::string> serve_args(const TempDir& dir) {
  return {"--data-dir", (dir / "data").string(), "--scenes", source_path("scenes"), "--max-queue", "100"};
}

/// A render of a second or so on one thread: long enough to be killed in.
json slow_body() {
  return {{"scene", {{"name", "cornell-bunny"}}},
          {"config", {{"width", 80}, {"height", 80}, {"spp", {6, 6}}, {"max_depth", 4}, {"threads", 1}}}};
}

TEST(ServerRestart, SigkillMidRenderLosesNoJobAndChangesNoPixel) {
  TempDir dir;
  std::vector<std::string> ids;
  std::string slow;
  {
    ServeProcess p(serve_args(dir));
    ASSERT_GT(p.port(), 0) << p.first_line();
    auto c = client_on(p.port());
    auto r = post_json(c, "/v1/jobs", slow_body());
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 202) << r->body;
    slow = json::parse(r->body)["id"];
    for (int i = 0; i < 4; ++i) {
      json body = render_body(inline_box(), tiny_config(16, i + 1));
      body["priority"] = i;  // the order after the restart is the stored one
      auto q = post_json(c, "/v1/jobs", body);
      ASSERT_TRUE(q);
      ASSERT_EQ(q->status, 202) << q->body;
      ids.push_back(json::parse(q->body)["id"]);
    }
    auto b = post_json(c, "/v1/batches", {{"scene", inline_box()}, {"config", tiny_config()}, {"sweep", {{"spp", {{1, 1}, {2, 1}}}}}});
    ASSERT_TRUE(b);
    ASSERT_EQ(b->status, 202) << b->body;
    const json batch = json::parse(b->body);
    for (const auto& j : batch["jobs"]) ids.push_back(j["id"]);
    for (int i = 0; i < 2000 && get_json(c, "/v1/jobs/" + slow).value("state", "") != "running"; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_EQ(get_json(c, "/v1/jobs/" + slow)["state"], "running");
    ASSERT_EQ(p.kill_hard(), 128 + SIGKILL);
  }
  ServeProcess again(serve_args(dir));
  ASSERT_GT(again.port(), 0) << again.first_line();
  auto c = client_on(again.port());
  const json st = wait_final(c, slow);
  EXPECT_EQ(st["state"], "done") << st.dump();
  EXPECT_EQ(st["attempts"], 2) << "the attempt the crash cut short counts";
  for (const auto& id : ids) EXPECT_EQ(wait_final(c, id)["state"], "done") << id;
  const json listing = get_json(c, "/v1/jobs?limit=100");
  std::set<std::string> listed;
  for (const auto& j : listing["jobs"]) listed.insert(j["id"].get<std::string>());
  EXPECT_EQ(listed.size(), ids.size() + 1) << "no job lost, none duplicated";

  // The image is the one an uninterrupted server renders from the same request.
  auto exr = c.Get(("/v1/jobs/" + slow + "/image.exr").c_str());
  ASSERT_TRUE(exr);
  ASSERT_EQ(exr->status, 200);
  TestServer fresh;
  auto fc = fresh.client();
  auto ref = post_json(fc, "/v1/render", slow_body());
  ASSERT_TRUE(ref);
  ASSERT_EQ(ref->status, 200) << ref->body;
  const RgbImage a = decode_exr(std::vector<uint8_t>(exr->body.begin(), exr->body.end()));
  const RgbImage b = decode_exr(std::vector<uint8_t>(ref->body.begin(), ref->body.end()));
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  EXPECT_TRUE(a.rgb == b.rgb) << "pixels differ after the restart";
}

TEST(ServerRestart, SecondServerOnOneDirectoryIsRefusedNamingTheFirst) {
  TempDir dir;
  ServeProcess first(serve_args(dir));
  ASSERT_GT(first.port(), 0) << first.first_line();
  std::string args = "serve --port 0";
  for (const auto& a : serve_args(dir)) args.append(" ").append(shell_quote(a));
  const CliOutcome second = run_tessera_logged(dir.path(), args);
  EXPECT_EQ(second.code, 2) << second.err;
  EXPECT_NE(second.err.find("pid " + std::to_string(first.pid())), std::string::npos) << second.err;
  EXPECT_EQ(std::count(second.err.begin(), second.err.end(), '\n'), 1) << second.err;
}

TEST(ServerRestart, CorruptDatabaseIsRefusedWithOneLine) {
  TempDir dir;
  std::filesystem::create_directories(dir / "data");
  std::ofstream(dir / "data/jobs.db") << std::string(4096, '#');
  std::string args = "serve --port 0";
  for (const auto& a : serve_args(dir)) args.append(" ").append(shell_quote(a));
  const CliOutcome r = run_tessera_logged(dir.path(), args);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("jobs.db"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

}  // namespace
}  // namespace tessera::test
