// 32 clients at once, each with its own render: every answer arrives, and
// each is the image of its own request (checked against the library's
// render of the same config), never another client's.
#include "server/base64.h"
#include "scheduler/render_scene.h"
#include "support/server_fixture.h"
#include "io/exr_io.h"

#include <atomic>
#include <thread>
#include <cstring>
#include <set>

namespace tessera::test {
namespace {

constexpr int kClients = 32;

RenderConfig config_for(int i) {
  RenderConfig c;
  c.width = 16 + i % 4;  // sizes differ too, so a mixed-up answer cannot pass by chance
  c.height = 16;
  c.spp = {1, 1};
  c.max_depth = 3;
  c.sampler = SamplerType::Independent;
  c.seed = uint64_t(i);
  return c;
}

TEST(ServerConcurrency, ThirtyTwoClientsGetTheirOwnImages) {
  TestServer s;  // 8 HTTP threads: most clients wait for a worker, all must be answered
  // A small inline scene: the test is about the service, not the BVH build.
  const GltfBuilder box = furnace_box(vec3(0.6f), vec3(0.4f));
  const Scene scene = box.load();
  ArenaPool pool;
  std::vector<std::vector<float>> expected;
  for (int i = 0; i < kClients; ++i) expected.push_back(render_scene(pool, scene, config_for(i)).film.rgb());

  struct Answer {
    int status = 0;
    std::string job;
    uint64_t seed = ~0ull;
    RgbImage image;
    std::string error;
  };
  std::vector<Answer> answers(kClients);
  std::atomic<int> ready{0};
  std::vector<std::thread> clients;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kClients; ++i) {
    clients.emplace_back([&, i] {
      auto c = s.client(120);
      const bool as_json = i % 3 == 0;
      const nlohmann::json body = render_body({{"gltf", box.json()}}, config_for(i).to_json());
      ready++;
      while (ready < kClients) std::this_thread::yield();  // all start together
      auto r = post_json(c, "/v1/render", body, as_json ? httplib::Headers{{"Accept", "application/json"}} : httplib::Headers{});
      Answer& a = answers[size_t(i)];
      if (!r) {
        a.error = httplib::to_string(r.error());
        return;
      }
      a.status = r->status;
      if (r->status != 200) {
        a.error = r->body;
        return;
      }
      try {
        if (as_json) {
          const nlohmann::json j = nlohmann::json::parse(r->body);
          a.job = j["id"];
          a.seed = j["stats"]["config"]["seed"];
          a.image = decode_exr(*server::base64_decode(j["image_exr_base64"].get<std::string>()));
        } else {
          a.job = r->get_header_value("X-Tessera-Job");
          a.seed = nlohmann::json::parse(r->get_header_value("X-Tessera-Stats"))["config"]["seed"];
          a.image = decode(r->body);
        }
      } catch (const std::exception& e) {
        a.error = e.what();
      }
    });
  }
  for (auto& t : clients) t.join();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(seconds, 90.0) << "32 tiny renders";

  std::set<std::string> jobs;
  for (int i = 0; i < kClients; ++i) {
    SCOPED_TRACE("client " + std::to_string(i));
    const Answer& a = answers[size_t(i)];
    ASSERT_EQ(a.status, 200) << a.error;
    EXPECT_EQ(a.seed, uint64_t(i));
    ASSERT_EQ(a.image.width, config_for(i).width);
    ASSERT_EQ(a.image.rgb.size(), expected[size_t(i)].size());
    EXPECT_EQ(std::memcmp(a.image.rgb.data(), expected[size_t(i)].data(), a.image.rgb.size() * sizeof(float)), 0)
        << "client " << i << " got an image that is not its own";
    jobs.insert(a.job);
  }
  EXPECT_EQ(jobs.size(), size_t(kClients)) << "every request is its own job";
  EXPECT_EQ(server_metric(s, "tessera_jobs{state=\"done\"}"), double(kClients));
  // The request counter is bumped after the answer is written: wait for the last one.
  const std::string answered = "tessera_http_requests_total{route=\"POST /v1/render\",code=\"200\"}";
  EXPECT_EQ(wait_metric(s, answered, double(kClients)), double(kClients));
  EXPECT_EQ(server_metric(s, "tessera_queue_length"), 0.0);
}

// One dispatcher: jobs of one priority start in the order they arrived,
// each only after the one before it has finished, and no two are ever
// running at once (sampled from /metrics while they run).
TEST(ServerConcurrency, JobsRunOneAtATimeInArrivalOrder) {
  TestServer s;
  auto c = s.client();
  std::atomic<bool> done{false};
  std::atomic<double> most_running{0.0};
  std::atomic<int> samples{0};
  std::thread watcher([&] {
    while (!done) {
      const double n = server_metric(s, "tessera_jobs{state=\"running\"}");
      if (n > most_running) most_running = n;
      ++samples;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  std::vector<std::string> ids;
  for (int i = 0; i < 6; ++i) {
    // Progressive passes for 0.1 s each, on 1 or 2 threads.
    nlohmann::json cfg = tiny_config(16 + 4 * i);
    cfg["time_limit_s"] = 0.1;
    cfg["threads"] = 1 + i % 2;
    auto r = post_json(c, "/v1/jobs", render_body(inline_box(), cfg));
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 202) << r->body;
    ids.push_back(json_of(r)["id"]);
  }
  std::vector<nlohmann::json> st;
  for (const std::string& id : ids) st.push_back(wait_job(s, id));
  done = true;
  watcher.join();
  for (size_t i = 0; i < st.size(); ++i) {
    ASSERT_EQ(st[i]["state"], "done") << st[i].dump();
    EXPECT_LE(st[i]["started_at"].get<double>(), st[i]["finished_at"].get<double>());
    if (i == 0) continue;
    EXPECT_LT(st[i - 1]["created_at"].get<double>(), st[i]["started_at"].get<double>());
    // Started only once the one that arrived before it had finished.
    EXPECT_LE(st[i - 1]["finished_at"].get<double>(), st[i]["started_at"].get<double>()) << "jobs " << i - 1 << " and " << i;
  }
  EXPECT_GT(samples.load(), 10);
  EXPECT_EQ(most_running.load(), 1.0);
}

}  // namespace
}  // namespace tessera::test
