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

}  // namespace
}  // namespace tessera::test
