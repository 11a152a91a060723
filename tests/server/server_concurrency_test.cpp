// 32 clients at once, each with its own render: every answer arrives, and
// each is the image of its own request (checked against the library's
// render of the same config), never another client's.
#include "server/base64.h"
#include "scheduler/render_scene.h"
#include "support/server_fixture.h"
#include "io/exr_io.h"

#include <atomic>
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

}  // namespace
}  // namespace tessera::test
