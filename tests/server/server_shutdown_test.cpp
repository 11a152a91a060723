// `tessera serve` as a process: it prints where it listens, and SIGTERM or
// SIGINT stops it with exit status 0 within seconds, cancelling (default)
// or finishing (--on-shutdown finish) the job in flight.
#include "support/server_fixture.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <future>

extern char** environ;

namespace tessera::test {
namespace {

using namespace std::chrono_literals;

class ServeProcess {
 public:
  explicit ServeProcess(const std::vector<std::string>& extra) {
    int out[2];
    EXPECT_EQ(pipe(out), 0);
    std::vector<std::string> args = {TESSERA_BINARY, "serve", "--port", "0", "--scenes", source_path("scenes")};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&fa, out[0]);
    EXPECT_EQ(posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&fa);
    close(out[1]);
    out_ = out[0];
    // "tessera serve: listening on http://127.0.0.1:PORT ..."
    std::string line;
    const auto end = std::chrono::steady_clock::now() + 20s;
    while (line.find('\n') == std::string::npos && std::chrono::steady_clock::now() < end) {
      pollfd p{out_, POLLIN, 0};
      if (poll(&p, 1, 100) <= 0) continue;
      char buf[256];
      const ssize_t n = read(out_, buf, sizeof buf);
      if (n <= 0) break;
      line.append(buf, size_t(n));
    }
    const auto at = line.find("127.0.0.1:");
    if (at != std::string::npos) port_ = std::atoi(line.c_str() + at + 10);
  }
  ~ServeProcess() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    close(out_);
  }
  [[nodiscard]] int port() const { return port_; }
  void signal(int sig) { kill(pid_, sig); }
  /// The exit status, or −1 if it has not exited within `limit`.
  int wait_exit(std::chrono::milliseconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(10ms);
    }
    return -1;
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_connection_timeout(5, 0);
    c.set_read_timeout(60, 0);
    return c;
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  int port_ = -1;
  bool exited_ = false;
};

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
  ServeProcess p({});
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
  ServeProcess p({"--on-shutdown", "finish"});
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
