// `tessera serve` as a process: it prints where it listens, and SIGTERM or
// SIGINT stops it with exit status 0 within seconds, cancelling the
// synchronous job in flight (default) or finishing it (--on-shutdown finish).
#include "support/serve_process.h"
#include "support/server_fixture.h"

#include <future>

namespace tessera::test {
namespace {

using namespace std::chrono_literals;

bool wait_running(const ServeProcess& p) {
  auto c = p.client();
  for (int i = 0; i < 2000; ++i) {
    auto m = c.Get("/metrics");
    if (m && metric(m->body, "tessera_jobs{state=\"running\"}") >= 1.0) return true;
    std::this_thread::sleep_for(5ms);
  }
  return false;
}

bool wait_running_in(const TestServer& s) {
  for (int i = 0; i < 2000; ++i) {
    if (server_metric(s, "tessera_jobs{state=\"running\"}") >= 1.0) return true;
    std::this_thread::sleep_for(5ms);
  }
  return false;
}

TEST(ServerShutdown, SigtermCancelsTheRunningJobAndExitsZero) {
  ServeProcess p({"--ephemeral", "--scenes", source_path("scenes")});
  ASSERT_GT(p.port(), 0) << "tessera serve did not say where it listens";
  // A waiting render that would take many seconds.
  auto waiting = std::async(std::launch::async, [&] {
    auto c = p.client();
    auto r = post_json(c, "/v1/render",
                       render_body(named("cornell-bunny"), {{"width", 256}, {"height", 256}, {"spp", {8, 8}}, {"tile_size", 8}}));
    return r ? r->status : 0;
  });
  ASSERT_TRUE(wait_running(p));
  const auto t0 = std::chrono::steady_clock::now();
  p.signal(SIGTERM);
  EXPECT_EQ(p.wait_exit(10s), 0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  EXPECT_EQ(waiting.get(), 503) << "the waiting client is told the server is shutting down";
}

TEST(ServerShutdown, SigintWithFinishRendersTheJobInFlight) {
  ServeProcess p({"--ephemeral", "--scenes", source_path("scenes"), "--on-shutdown", "finish"});
  ASSERT_GT(p.port(), 0);
  auto waiting = std::async(std::launch::async, [&] {
    auto c = p.client();
    auto r = post_json(c, "/v1/render",
                       render_body(named("cornell-bunny"), {{"width", 48}, {"height", 48}, {"spp", {2, 2}}, {"tile_size", 8}}));
    return r ? r->status : 0;
  });
  ASSERT_TRUE(wait_running(p));
  p.signal(SIGINT);
  EXPECT_EQ(waiting.get(), 200) << "finish mode completes the render in flight";
  EXPECT_EQ(p.wait_exit(10s), 0);
}

// While a server finishes its queue on the way down, it still answers, but
// takes nothing new: /healthz and every new request get 503 shutting_down.
TEST(ServerShutdown, WhileShuttingDownNewRequestsAndHealthzGet503) {
  server::ServerOptions o = test_options();
  o.on_shutdown = server::ShutdownMode::Finish;
  TestServer s(o);
  auto c = s.client();
  nlohmann::json cfg = tiny_config(32);
  cfg["time_limit_s"] = 1.0;  // runs for a second whatever the machine
  auto job = post_json(c, "/v1/jobs", render_body(inline_box(), cfg));
  ASSERT_TRUE(job);
  ASSERT_EQ(job->status, 202);
  const std::string id = json_of(job)["id"];
  auto healthy = c.Get("/healthz");
  ASSERT_TRUE(healthy);
  EXPECT_EQ(healthy->status, 200);
  ASSERT_TRUE(wait_running_in(s));

  auto stopping = std::async(std::launch::async, [&] { return s.server().shutdown(); });
  // /healthz turns 503 once the shutdown begins (the job keeps it from ending).
  auto h = c.Get("/healthz");
  for (int i = 0; i < 500 && h && h->status != 503; ++i) {
    std::this_thread::sleep_for(1ms);
    h = c.Get("/healthz");
  }
  ASSERT_TRUE(h);
  EXPECT_EQ(h->status, 503);
  EXPECT_EQ(error_code(h), "shutting_down");
  auto render = post_json(c, "/v1/render", render_body(inline_box()));
  auto queued = post_json(c, "/v1/jobs", render_body(inline_box()));
  auto batch = post_json(c, "/v1/batches", {{"jobs", {render_body(inline_box())}}});
  for (const httplib::Result* r : {&render, &queued, &batch}) {
    ASSERT_TRUE(*r);
    EXPECT_EQ((*r)->status, 503) << (*r)->body;
    EXPECT_EQ(error_code(*r), "shutting_down");
  }
  // The answers came while the job in flight was still rendering.
  EXPECT_EQ(json_of(c.Get(("/v1/jobs/" + id).c_str()))["state"], "running");
  EXPECT_TRUE(stopping.get());
}

}  // namespace
}  // namespace tessera::test
