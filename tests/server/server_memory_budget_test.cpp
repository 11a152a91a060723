// One memory budget per server (--max-memory), end to end on the real
// binary where memory is what is measured (/proc/PID/status VmHWM, VmRSS):
// a small glTF whose accessor without a bufferView declares 64 M elements is
// refused, however many primitives share it, before anything is allocated;
// a PNG of 16384 x 4096 (~65 KB) is charged by its header, so an
// over-budget one is refused naming the image and the limit, and queued
// jobs hold their request's bytes, not decoded textures; in-memory images
// and films are held to their shares.
#include "support/hostile_scenes.h"
#include "support/serve_process.h"
#include "support/server_fixture.h"

#include <fstream>
#include <sstream>

namespace tessera::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

constexpr uint64_t kMiB = 1ull << 20;

/// A field of /proc/PID/status in bytes (VmHWM: peak resident, VmRSS: now); 0 unread.
uint64_t proc_status_bytes(pid_t pid, const std::string& key) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind(key + ":", 0) != 0) continue;
    std::istringstream in(line.substr(key.size() + 1));
    uint64_t kb = 0;
    in >> kb;
    return kb * 1024;
  }
  return 0;
}

void expect_healthy(const ServeProcess& p) {
  auto c = p.client();
  auto h = c.Get("/healthz");
  ASSERT_TRUE(h) << "no answer to /healthz";
  EXPECT_EQ(h->status, 200);
}

std::string error_message(const httplib::Result& r) {
  const json j = json_of(r);
  return j.is_object() && j.contains("error") ? j["error"].value("message", "") : "";
}

/// Polls a job of a server process until it is final (at most `limit`).
json wait_process_job(const ServeProcess& p, const std::string& id, std::chrono::seconds limit = 120s) {
  auto c = p.client();
  const auto end = std::chrono::steady_clock::now() + limit;
  json st;
  while (std::chrono::steady_clock::now() < end) {
    auto r = c.Get(("/v1/jobs/" + id).c_str());
    if (!r) break;
    st = json::parse(r->body);
    const std::string s = st.value("state", "");
    if (s == "done" || s == "failed" || s == "cancelled") return st;
    std::this_thread::sleep_for(20ms);
  }
  return st;
}

TEST(ServerMemoryBudget, HugeAccessorWithoutBufferViewIsRefusedAndPeakRssStaysUnderTheBudget) {
  ServeProcess p({"--ephemeral", "--max-memory", std::to_string(512 * kMiB), "--scenes", source_path("scenes")});
  ASSERT_GT(p.port(), 0);
  auto c = p.client();
  for (int primitives : {1, 8}) {
    const json scene = {{"gltf", implicit_accessor_gltf(size_t(1) << 26, primitives)}};
    for (const char* path : {"/v1/jobs", "/v1/render"}) {
      auto r = post_json(c, path, render_body(scene));
      ASSERT_TRUE(r) << path;
      EXPECT_EQ(r->status, 422) << path << " " << r->body;
      EXPECT_EQ(error_code(r), "over_budget") << r->body;
      EXPECT_NE(error_field(r).find("attributes.POSITION"), std::string::npos) << r->body;
      EXPECT_NE(error_message(r).find("accessors[0]"), std::string::npos) << r->body;
      EXPECT_NE(error_message(r).find("67108864 elements"), std::string::npos) << r->body;
      EXPECT_NE(error_message(r).find("--max-memory"), std::string::npos) << r->body;
    }
    auto b = post_json(c, "/v1/batches", {{"jobs", {render_body(named("cornell-bunny")), render_body(scene)}}});
    ASSERT_TRUE(b);
    EXPECT_EQ(b->status, 422) << b->body;
    EXPECT_EQ(error_code(b), "over_budget");
    EXPECT_EQ(error_field(b).rfind("jobs[1].", 0), 0u) << b->body;
    expect_healthy(p);
  }
  // One within the budget renders: 1 M elements shared by 8 primitives.
  const json fits = {{"gltf", implicit_accessor_gltf(size_t(1) << 20, 8)}};
  auto r = post_json(c, "/v1/render", render_body(fits));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  auto j = post_json(c, "/v1/jobs", render_body(fits, tiny_config(16, 2)));
  ASSERT_TRUE(j);
  ASSERT_EQ(j->status, 202) << j->body;
  EXPECT_EQ(wait_process_job(p, json::parse(j->body)["id"])["state"], "done");
  expect_healthy(p);
  const uint64_t peak = proc_status_bytes(p.pid(), "VmHWM");
  ASSERT_GT(peak, 0u);
  EXPECT_LT(peak, 512 * kMiB) << "peak RSS " << peak / kMiB << " MiB";
  std::printf("[ figures  ] peak RSS %llu MiB under --max-memory 512 MiB\n", (unsigned long long)(peak / kMiB));
}

TEST(ServerMemoryBudget, PngBombOverTheBudgetIsRefusedNamingTheImageAndTheLimit) {
  ServeProcess p({"--ephemeral", "--max-memory", std::to_string(512 * kMiB)});
  ASSERT_GT(p.port(), 0);
  const std::vector<uint8_t> png = flat_png(16384, 4096);
  ASSERT_LT(png.size(), 200'000u);
  auto c = p.client();
  for (const char* path : {"/v1/jobs", "/v1/render"}) {
    auto r = post_json(c, path, render_body({{"gltf", textured_gltf(png, 8)}}));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 422) << r->body;
    EXPECT_EQ(error_code(r), "over_budget") << r->body;
    EXPECT_NE(error_field(r).find("images[0]"), std::string::npos) << r->body;
    EXPECT_NE(error_message(r).find("16384x4096"), std::string::npos) << r->body;
    // Half of --max-memory, less the 16 x 16 film's 256 bytes a pixel.
    EXPECT_NE(error_message(r).find(std::to_string(256 * kMiB - 16 * 16 * 256)), std::string::npos) << r->body;
    EXPECT_NE(error_message(r).find("--max-memory"), std::string::npos) << r->body;
  }
  expect_healthy(p);
  const uint64_t peak = proc_status_bytes(p.pid(), "VmHWM");
  EXPECT_LT(peak, 256 * kMiB) << "refused by the header, nothing decoded: peak " << peak / kMiB << " MiB";
}

TEST(ServerMemoryBudget, QueuedJobsHoldTheirBytesAndDecodeTexturesWhenTheyRun) {
  ServeProcess p({"--ephemeral", "--max-memory", std::to_string(2048 * kMiB), "--scenes", source_path("scenes")});
  ASSERT_GT(p.port(), 0);
  auto c = p.client();
  // A long job in front, so the others stay queued.
  auto blocker = post_json(c, "/v1/jobs", render_body(named("cornell-bunny"), {{"width", 64}, {"height", 64}, {"spp", {4096, 1}}, {"threads", 1}, {"tile_size", 8}}));
  ASSERT_TRUE(blocker);
  ASSERT_EQ(blocker->status, 202) << blocker->body;
  const std::string blocker_id = json::parse(blocker->body)["id"];
  const std::vector<uint8_t> png = flat_png(16384, 4096);  // 320 MiB to decode: within a 1 GiB request
  const uint64_t before = proc_status_bytes(p.pid(), "VmRSS");
  std::vector<std::string> ids;
  for (int i = 0; i < 4; ++i) {  // four different scenes: no cache shares them
    auto r = post_json(c, "/v1/jobs", render_body({{"gltf", textured_gltf(png, 1, "job " + std::to_string(i))}}, tiny_config(8, 1)));
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 202) << r->body;
    ids.push_back(json::parse(r->body)["id"]);
    EXPECT_EQ(json::parse(c.Get(("/v1/jobs/" + ids.back()).c_str())->body)["state"], "queued");
  }
  expect_healthy(p);
  const uint64_t queued = proc_status_bytes(p.pid(), "VmRSS");
  EXPECT_LT(queued, before + 128 * kMiB) << "four queued jobs raised RSS from " << before / kMiB << " to " << queued / kMiB
                                          << " MiB (a decoded texture is 256 MiB)";
  std::printf("[ figures  ] RSS %llu MiB before, %llu MiB with 4 texture bombs queued\n",
              (unsigned long long)(before / kMiB), (unsigned long long)(queued / kMiB));
  // Out of the way: the first runs and decodes its texture, the rest are cancelled.
  ASSERT_TRUE(c.Delete(("/v1/jobs/" + blocker_id).c_str()));
  for (size_t i = 1; i < ids.size(); ++i) ASSERT_TRUE(c.Delete(("/v1/jobs/" + ids[i]).c_str()));
  const json done = wait_process_job(p, ids[0]);
  EXPECT_EQ(done["state"], "done") << done.dump();
  EXPECT_GT(proc_status_bytes(p.pid(), "VmHWM"), before + 200 * kMiB) << "the texture was decoded when the job ran";
  expect_healthy(p);
}

TEST(ServerMemoryBudget, InMemoryImagesAreHeldToAQuarterOfTheBudget) {
  server::ServerOptions o = test_options();
  o.max_memory = 16 * kMiB;  // 4 MiB of kept images; --keep-bytes is 8 GiB
  TestServer s(o);
  auto c = s.client();
  std::vector<std::string> ids;
  for (int i = 0; i < 32; ++i) {
    auto r = post_json(c, "/v1/jobs", render_body(inline_box(), tiny_config(128, 1)));
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 202) << r->body;
    ids.push_back(json::parse(r->body)["id"]);
    ASSERT_EQ(wait_job(s, ids.back())["state"], "done");
  }
  auto last = c.Get(("/v1/jobs/" + ids.back() + "/image.exr").c_str());
  ASSERT_TRUE(last);
  EXPECT_EQ(last->status, 200);
  auto first = c.Get(("/v1/jobs/" + ids.front()).c_str());
  ASSERT_TRUE(first);
  EXPECT_EQ(first->status, 404) << "32 images of 128 x 128 (192 KiB of RGB each) are more than 4 MiB: the oldest go first";
}

TEST(ServerMemoryBudget, FilmOverTheRequestShareIsRefusedNamingTheWidth) {
  server::ServerOptions o = test_options();
  o.max_memory = 16 * kMiB;  // 8 MiB a request: a 256 x 256 film is 16 MiB
  TestServer s(o);
  auto c = s.client();
  for (const char* path : {"/v1/jobs", "/v1/render"}) {
    auto r = post_json(c, path, render_body(inline_box(), tiny_config(256, 1)));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 422) << r->body;
    EXPECT_EQ(error_code(r), "over_budget");
    EXPECT_EQ(error_field(r), "config.width");
  }
  auto ok = post_json(c, "/v1/render", render_body(inline_box(), tiny_config(64, 1)));
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200) << ok->body;
}

}  // namespace
}  // namespace tessera::test
