// The job store's costs, measured in one run on the machine at hand (report
// them with its `lscpu` model name):
//  1. accepting a job: POST /v1/jobs until the 202, which is sent after the
//     durable commit (SQLite WAL, synchronous=FULL): median and 99th percentile;
//  2. listing 1,000 queued jobs: GET /v1/jobs?limit=1000, median of 20;
//  3. a restart with those 1,000 jobs queued: seconds from constructing the
//     server to its first /healthz answer;
//  4. many small jobs (--jobs, default 10,000) submitted while the server is
//     restarted twice: jobs lost, duplicated, finished, and the jobs the
//     server still holds once done (bounded by --keep-jobs).
#include "server/render_server.h"
#include "server/sqlite_db.h"

#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

namespace {

using namespace tessera;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size())))];
}

/// A glowing closed box (12 triangles): renders in well under a millisecond.
json tiny_job(int priority = 0) {
  json cfg = {{"width", 8}, {"height", 8}, {"spp", {1, 1}}, {"max_depth", 2}, {"sampler", "independent"}};
  return {{"scene", {{"name", "cornell-bunny"}}}, {"config", cfg}, {"priority", priority}};
}

/// A job that holds the dispatcher for `seconds` (progressive passes to a time limit).
json blocker(double seconds) {
  json cfg = {{"width", 16}, {"height", 16}, {"spp", {1, 1}}, {"time_limit_s", seconds}};
  return {{"scene", {{"name", "cornell-bunny"}}}, {"config", cfg}, {"priority", 100}};
}

struct Server {
  explicit Server(const server::ServerOptions& o) : srv(o) {
    port = srv.bind();
    thread = std::thread([this] { srv.run(); });
  }
  ~Server() {
    srv.shutdown();
    thread.join();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(60, 0);
    return c;
  }
  server::RenderServer srv;
  int port = 0;
  std::thread thread;
};

std::string post_job(httplib::Client& c, const json& body) {
  auto r = c.Post("/v1/jobs", body.dump(), "application/json");
  if (!r || r->status != 202) return "";
  return json::parse(r->body)["id"].get<std::string>();
}

long rss_kib() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  int many = 10000;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--jobs" && i + 1 < argc) many = std::max(10, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: tessera_job_store_bench [--jobs N]\n");
      return 2;
    }
  }
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("tessera-job-store-bench-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  server::ServerOptions o;
  o.port = 0;
  o.scenes_dir = TESSERA_SOURCE_DIR "/scenes";
  o.data_dir = (dir / "data").string();
  o.max_queue = many + 16;
  o.keep_jobs = many + 16;  // part 4 counts every job in the database; then a restart applies 256
  o.http_threads = 8;

  // 1-3: 1,000 jobs queued behind a blocker.
  constexpr int kQueued = 1000;
  {
    Server s(o);
    auto c = s.client();
    const std::string b = post_job(c, blocker(120.0));
    std::vector<double> accept;
    for (int i = 0; i < kQueued; ++i) {
      const auto t0 = Clock::now();
      if (post_job(c, tiny_job()).empty()) {
        std::fprintf(stderr, "accept %d failed\n", i);
        return 1;
      }
      accept.push_back(since(t0) * 1e3);
    }
    std::vector<double> listing;
    size_t listed = 0;
    for (int i = 0; i < 20; ++i) {
      const auto t0 = Clock::now();
      auto r = c.Get("/v1/jobs?limit=1000&state=queued");
      listing.push_back(since(t0) * 1e3);
      listed = r ? json::parse(r->body)["jobs"].size() : 0;
    }
    std::printf("accept (202 after the durable commit): median %.2f ms, p99 %.2f ms over %d jobs\n",
                percentile(accept, 0.5), percentile(accept, 0.99), kQueued);
    std::printf("list %zu queued jobs: median %.1f ms over 20 requests\n", listed, percentile(listing, 0.5));
  }  // shut down: the stored jobs stay queued
  {
    const auto t0 = Clock::now();
    Server s(o);
    auto c = s.client();
    double healthy = -1.0;
    for (int i = 0; i < 10000; ++i) {
      auto r = c.Get("/healthz");
      if (r && r->status == 200) {
        healthy = since(t0);
        break;
      }
    }
    auto q = c.Get("/v1/jobs?limit=1000&state=queued");
    std::printf("restart with %d queued jobs: /healthz answered %.3f s after start, %zu jobs queued again\n", kQueued + 1,
                healthy, q ? json::parse(q->body)["jobs"].size() : 0);
    // Let the queue go: cancel the blocker.
    auto running = c.Get("/v1/jobs?state=running");
    const json run = running ? json::parse(running->body) : json::object({{"jobs", json::array()}});
    for (const auto& j : run["jobs"]) c.Delete(("/v1/jobs/" + j["id"].get<std::string>()).c_str());
  }

  // 4: many jobs, two restarts while they run.
  std::filesystem::remove_all(dir);
  std::set<std::string> accepted;
  const long rss0 = rss_kib();
  const auto t_all = Clock::now();
  for (int round = 0; round < 3; ++round) {
    Server s(o);
    auto c = s.client();
    const int n = round < 2 ? many / 2 : 0;  // half before the first restart, half before the second
    for (int i = 0; i < n; ++i) {
      const std::string id = post_job(c, tiny_job(i % 3));
      if (id.empty()) {
        std::fprintf(stderr, "accept failed in round %d\n", round);
        return 1;
      }
      accepted.insert(id);
    }
    if (round < 2) continue;  // restart now, with jobs queued and one running
    // The last start: wait for all to finish.
    for (;;) {
      auto r = c.Get("/healthz");
      if (r && json::parse(r->body)["queue_length"].get<int>() == 0) {
        auto run = c.Get("/v1/jobs?state=running&limit=1");
        if (run && json::parse(run->body)["jobs"].empty()) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  // Counted from the database, where every job stays while --keep-jobs allows.
  size_t done = 0, other = 0, dup = 0, missing = 0;
  {
    server::SqliteDb db((dir / "data/jobs.db").string());
    server::Statement rows(db, "SELECT id, state FROM jobs");
    std::set<std::string> seen;
    while (rows.step()) {
      dup += !seen.insert(rows.text(0)).second;
      (rows.text(1) == "done" ? done : other) += 1;
    }
    for (const auto& id : accepted) missing += !seen.count(id);
  }
  std::printf("%zu jobs accepted around 2 restarts, all finished in %.1f s: %zu done, %zu not done, %zu lost, %zu duplicated\n",
              accepted.size(), since(t_all), done, other, missing, dup);
  // A start with a lower --keep-jobs forgets the oldest finished jobs at once.
  o.keep_jobs = 256;
  size_t held = 0;
  {
    Server s(o);
    auto c = s.client();
    auto r = c.Get("/v1/jobs?limit=1000");
    held = r ? json::parse(r->body)["jobs"].size() : 0;
  }
  std::printf("restarted with --keep-jobs 256: %zu jobs held, %zu image files; process RSS %+ld KiB since the start of this part\n",
              held, size_t(std::distance(std::filesystem::directory_iterator(dir / "data/images"), {})), rss_kib() - rss0);
  const bool ok = missing == 0 && dup == 0 && other == 0 && held <= 256;
  std::filesystem::remove_all(dir);
  return ok ? 0 : 1;
}
