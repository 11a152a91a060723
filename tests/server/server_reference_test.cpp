// Config `reference` over HTTP: a named scene's reference is read from inside
// that scene's folder at request time and the stats carry the true error;
// inline scenes, paths out of the folder, missing files and mis-sized images
// are 4xx answers naming the field, never failed jobs.
#include "support/image_error.h"
#include "support/server_fixture.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace tessera::test {
namespace {

namespace fs = std::filesystem;

class ServerReference : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tessera_ref_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "scenes" / "refs");
    furnace_box(vec3(0.5f), vec3(0.5f)).write((dir_ / "scenes" / "box.gltf").string());
    opt_ = test_options();
    opt_.scenes_dir = dir_ / "scenes";
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// The EXR the server renders for `config`, saved as scenes/<name>.
  void save_reference(TestServer& s, const nlohmann::json& config, const std::string& name) {
    auto c = s.client();
    auto r = post_json(c, "/v1/render", render_body(named("box"), config));
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    std::ofstream(dir_ / "scenes" / name, std::ios::binary) << r->body;
  }

  fs::path dir_;
  server::ServerOptions opt_;
};

nlohmann::json stats_of(const httplib::Result& r) { return nlohmann::json::parse(r->get_header_value("X-Tessera-Stats")); }

TEST_F(ServerReference, NamedSceneGetsTheTrueErrorInItsStats) {
  TestServer s(opt_);
  save_reference(s, tiny_config(16, 4), "refs/box-16.exr");
  auto c = s.client();

  nlohmann::json same = tiny_config(16, 4);
  same["reference"] = "refs/box-16.exr";
  auto r = post_json(c, "/v1/render", render_body(named("box"), same));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const nlohmann::json st = stats_of(r);
  EXPECT_EQ(st["reference"], "refs/box-16.exr");
  EXPECT_EQ(st["mse"].get<double>(), 0.0) << "the same config renders the same image";
  EXPECT_EQ(st["relmse"].get<double>(), 0.0);
  EXPECT_TRUE(st["flip_note"].is_string() && !st["flip_note"].get<std::string>().empty()) << st.dump();

  nlohmann::json other = same;
  other["seed"] = 7;
  auto r2 = post_json(c, "/v1/render", render_body(named("box"), other));
  ASSERT_TRUE(r2);
  ASSERT_EQ(r2->status, 200) << r2->body;
  const nlohmann::json st2 = stats_of(r2);
  // The stats' error is the one of the image served against the reference
  // file, both decoded here (float EXRs: the film's own values).
  std::ifstream ref_file(dir_ / "scenes" / "refs" / "box-16.exr", std::ios::binary);
  const std::string ref_bytes((std::istreambuf_iterator<char>(ref_file)), std::istreambuf_iterator<char>());
  const TrueError want = true_error(decode(r2->body), decode(ref_bytes));
  ASSERT_GT(want.mse, 0.0) << "another seed differs from the reference";
  EXPECT_NEAR(st2["mse"].get<double>(), want.mse, 1e-6 * want.mse);
  EXPECT_NEAR(st2["relmse"].get<double>(), want.relmse, 1e-6 * want.relmse);

  auto plain = post_json(c, "/v1/render", render_body(named("box"), tiny_config(16, 4)));
  ASSERT_TRUE(plain);
  EXPECT_TRUE(stats_of(plain)["mse"].is_null()) << "no reference, no true error";
}

TEST_F(ServerReference, BadReferencesAre4xxNamingTheField) {
  std::ofstream(dir_ / "outside.exr") << "not read";
  fs::create_symlink(dir_ / "outside.exr", dir_ / "scenes" / "link.exr");
  TestServer s(opt_);
  save_reference(s, tiny_config(16, 1), "box-16.exr");
  auto c = s.client();

  struct Case {
    nlohmann::json scene;
    std::string reference;
    int status;
  };
  const Case cases[] = {
      {named("box"), "../outside.exr", 403},  {named("box"), "/etc/passwd", 403},
      {named("box"), "link.exr", 403},         {named("box"), "missing.exr", 404},
      {inline_box(), "box-16.exr", 403},       {named("box"), "box.gltf", 422},
  };
  for (const Case& k : cases) {
    nlohmann::json cfg = tiny_config(16, 1);
    cfg["reference"] = k.reference;
    auto r = post_json(c, "/v1/render", render_body(k.scene, cfg));
    ASSERT_TRUE(r) << k.reference;
    EXPECT_EQ(r->status, k.status) << k.reference << ": " << r->body;
    EXPECT_EQ(error_field(r), "config.reference") << k.reference << ": " << r->body;
  }
  // The right file at the wrong size: 422, and the message says both sizes.
  nlohmann::json big = tiny_config(24, 1);
  big["reference"] = "box-16.exr";
  auto r = post_json(c, "/v1/render", render_body(named("box"), big));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(error_field(r), "config.reference");
  EXPECT_NE(r->body.find("16x16"), std::string::npos) << r->body;
  EXPECT_NE(r->body.find("24x24"), std::string::npos) << r->body;
  expect_still_serves(s);
}

TEST_F(ServerReference, BatchEntriesAndSweepsCheckTheirOwnReference) {
  TestServer s(opt_);
  save_reference(s, tiny_config(16, 1), "box-16.exr");
  auto c = s.client();
  nlohmann::json good = tiny_config(16, 1);
  good["reference"] = "box-16.exr";
  nlohmann::json bad = good;
  bad["reference"] = "nope.exr";
  auto r = post_json(c, "/v1/batches", {{"jobs", {render_body(named("box"), good), render_body(named("box"), bad)}}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404) << r->body;
  EXPECT_EQ(error_field(r), "jobs[1].config.reference") << r->body;

  // A sweep over width: the 24-pixel entry no longer fits the reference.
  auto sw = post_json(c, "/v1/batches", {{"scene", named("box")}, {"config", good}, {"sweep", {{"width", {16, 24}}}}});
  ASSERT_TRUE(sw);
  EXPECT_EQ(sw->status, 422) << sw->body;
  EXPECT_EQ(error_field(sw), "sweep[1].reference") << sw->body;

  // A sweep over threads keeps one reference, and every job reports against it.
  auto ok = post_json(c, "/v1/batches", {{"scene", named("box")}, {"config", good}, {"sweep", {{"threads", {1, 2}}}}});
  ASSERT_TRUE(ok);
  ASSERT_EQ(ok->status, 202) << ok->body;
  const std::string id = json_of(ok)["id"];
  nlohmann::json st;
  for (int i = 0; i < 500; ++i) {
    st = json_of(c.Get(("/v1/batches/" + id).c_str()));
    if (st["state"] == "done") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(st["state"], "done") << st.dump();
  for (const auto& j : st["jobs"]) EXPECT_EQ(j["stats"]["mse"].get<double>(), 0.0) << j.dump();
  for (const auto& row : st["summary"]["rows"]) EXPECT_EQ(row["relmse"].get<double>(), 0.0) << row.dump();
}

}  // namespace
}  // namespace tessera::test
