// The dispatcher's FrameRenderer hook, which `serve --mpi` fills: what a
// renderer adds to the stats reaches the job's status, its EXR header (kept
// in memory or in the data directory) and /metrics, and the renderer gets
// the job's stored request, from which another process loads the same job.
#include "support/server_fixture.h"
#include "support/temp_dir.h"

#include <OpenImageIO/imageio.h>

#include <atomic>
#include <fstream>
#include <mutex>

namespace tessera::test {
namespace {

struct Recorder {
  std::mutex mu;
  std::vector<std::string> bodies;
};

server::FrameRenderer tagging_renderer(Recorder& rec) {
  return [&rec](ArenaPool& pool, const server::Job& job, const server::RenderRequest& req, const RenderConfig& cfg,
                const RenderCallbacks& cb) {
    {
      std::lock_guard lock(rec.mu);
      rec.bodies.push_back(job.request_body().dump());
    }
    server::RenderedFrame f = server::render_here(pool, job, req, cfg, cb);
    f.extra_stats = {{"ranks", 3}, {"rank_tiles", {4, 5, 6}}};
    f.rank_tiles = {4, 5, 6};
    return f;
  };
}

std::string exr_attribute(const std::string& bytes, const TempDir& dir, const std::string& name) {
  const std::string file = (dir / "job.exr").string();
  std::ofstream(file, std::ios::binary) << bytes;
  auto in = OIIO::ImageInput::open(file);
  EXPECT_TRUE(in) << OIIO::geterror();
  return in ? in->spec().get_string_attribute(name) : "";
}

void expect_tagged_job(TestServer& s, const TempDir& dir) {
  auto c = s.client();
  const nlohmann::json cfg = tiny_config(24, 2);
  auto r = post_json(c, "/v1/jobs", render_body(named("cornell-bunny"), cfg));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const std::string id = nlohmann::json::parse(r->body)["id"];
  const nlohmann::json st = wait_job(s, id);
  ASSERT_EQ(st["state"], "done") << st.dump();
  EXPECT_EQ(st["stats"]["ranks"], 3);
  EXPECT_EQ(st["stats"]["rank_tiles"], nlohmann::json::array({4, 5, 6}));
  EXPECT_EQ(st["stats"]["config"]["width"], 24);  // the renderer's keys join the document, not replace it
  auto img = c.Get(("/v1/jobs/" + id + "/image.exr").c_str());
  ASSERT_TRUE(img);
  ASSERT_EQ(img->status, 200);
  EXPECT_EQ(exr_attribute(img->body, dir, "tessera:rank_tiles"), "[4,5,6]");
}

TEST(ServerFrameRenderer, ARenderersStatsReachTheJobItsImageAndTheMetrics) {
  for (const bool durable : {false, true}) {
    SCOPED_TRACE(durable ? "data directory" : "in memory");
    TempDir dir("tessera-frame-renderer");
    server::ServerOptions opt = test_options();
    opt.ranks = 3;
    if (durable) opt.data_dir = (dir / "data").string();
    Recorder rec;
    TestServer s(opt, tagging_renderer(rec));
    expect_tagged_job(s, dir);
    expect_tagged_job(s, dir);

    auto c = s.client();
    EXPECT_EQ(json_of(c.Get("/healthz"))["ranks"], 3);
    auto m = c.Get("/metrics");
    ASSERT_TRUE(m);
    EXPECT_EQ(metric(m->body, "tessera_mpi_ranks"), 3.0) << m->body;
    EXPECT_EQ(metric(m->body, "tessera_rank_tiles_total{rank=\"0\"}"), 8.0) << m->body;
    EXPECT_EQ(metric(m->body, "tessera_rank_tiles_total{rank=\"2\"}"), 12.0) << m->body;

    // The body the renderer got loads the same request: the scene as sent, every config key.
    std::lock_guard lock(rec.mu);
    ASSERT_EQ(rec.bodies.size(), 2u);
    const nlohmann::json body = nlohmann::json::parse(rec.bodies[0]);
    EXPECT_EQ(body["scene"], named("cornell-bunny"));
    EXPECT_EQ(RenderConfig::from_json(body["config"]).to_json(), RenderConfig::from_json(tiny_config(24, 2)).to_json());
  }
}

TEST(ServerFrameRenderer, AloneTheServerReportsOneRank) {
  TestServer s;
  auto c = s.client();
  EXPECT_EQ(json_of(c.Get("/healthz"))["ranks"], 1);
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(metric(m->body, "tessera_mpi_ranks"), 1.0);
  EXPECT_EQ(metric(m->body, "tessera_rank_tiles_total{rank=\"0\"}"), 0.0);
}

}  // namespace
}  // namespace tessera::test
