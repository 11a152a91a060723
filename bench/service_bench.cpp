// The service's overhead, measured in one run so the machine's load affects
// both sides alike:
//  1. the same ~1 s render through POST /v1/render (HTTP, JSON, queue,
//     dispatcher, EXR encode, transfer) and through the library
//     (render_scene + encode_exr on a loaded scene), interleaved, as a ratio
//     of medians (goal <= 1.01);
//  2. requests/s for tiny renders (16x16, 1 spp) with 1, 8 and 32 clients,
//     for a 12-triangle inline scene (with the default halton-owen sampler,
//     whose per-tile setup dominates, and with the independent sampler, where
//     the service's own cost shows) and for the named cornell-bunny, with its
//     built BVH reused across jobs (the prepared-scene cache) and, beside it
//     on a second server, built for every job (--scene-cache-bytes 0);
//  3. a 64-job sweep of 128x128 renders: its wall time against the sum of
//     its render times plus one build (goal <= 1.10).
#include "server/base64.h"
#include "io/exr_io.h"
#include "io/gltf_loader.h"
#include "server/render_server.h"
#include "scheduler/render_scene.h"
#include "scheduler/stats_document.h"

#include <httplib.h>

#include <algorithm>
#include <cmath>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace tessera;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

/// A closed, glowing box (12 triangles) seen from inside: rendering it costs
/// next to nothing, so what is measured is the service.
nlohmann::json tiny_scene() {
  using nlohmann::json;
  const float p[] = {-1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1, -1, -1, 1, 1, -1, 1, 1, 1, 1, -1, 1, 1};
  const uint32_t idx[] = {0, 1, 2, 0, 2, 3, 4, 7, 6, 4, 6, 5, 0, 4, 5, 0, 5, 1,
                          3, 2, 6, 3, 6, 7, 0, 3, 7, 0, 7, 4, 1, 5, 6, 1, 6, 2};
  std::vector<uint8_t> bin(sizeof p + sizeof idx);
  std::memcpy(bin.data(), p, sizeof p);
  std::memcpy(bin.data() + sizeof p, idx, sizeof idx);
  json prim = {{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"material", 0}};
  json mesh = {{"primitives", json::array({prim})}};
  json material = {{"pbrMetallicRoughness", {{"baseColorFactor", {0.7, 0.7, 0.7, 1.0}}, {"metallicFactor", 0.0}}},
                   {"emissiveFactor", {0.3, 0.3, 0.3}}};
  json camera = {{"type", "perspective"}, {"perspective", {{"yfov", 1.0}, {"znear", 0.01}}}};
  json positions = {{"bufferView", 0}, {"componentType", 5126}, {"count", 8}, {"type", "VEC3"},
                    {"min", {-1, -1, -1}}, {"max", {1, 1, 1}}};
  json indices = {{"bufferView", 1}, {"componentType", 5125}, {"count", 36}, {"type", "SCALAR"}};
  json views = json::array({json{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", sizeof p}},
                            json{{"buffer", 0}, {"byteOffset", sizeof p}, {"byteLength", sizeof idx}}});
  json buffer = {{"byteLength", bin.size()},
                 {"uri", "data:application/octet-stream;base64," + server::base64_encode(bin.data(), bin.size())}};
  json doc;
  doc["asset"] = {{"version", "2.0"}};
  doc["scene"] = 0;
  doc["scenes"] = json::array({json{{"nodes", {0, 1}}}});
  doc["nodes"] = json::array({json{{"mesh", 0}}, json{{"camera", 0}, {"translation", {0.0, 0.0, 0.5}}}});
  doc["cameras"] = json::array({camera});
  doc["meshes"] = json::array({mesh});
  doc["materials"] = json::array({material});
  doc["accessors"] = json::array({positions, indices});
  doc["bufferViews"] = views;
  doc["buffers"] = json::array({buffer});
  return doc;
}

struct Args {
  std::string scenes = TESSERA_SOURCE_DIR "/scenes";
  double target_seconds = 1.0;
  int pairs = 5;
  double duration = 3.0;
  int sweep_size = 64;
};

/// Requests/s with `clients` threads each posting `body` for `duration` seconds.
double throughput(int port, const std::string& body, int clients, double duration, int* failures) {
  std::atomic<int> done{0}, failed{0}, ready{0};
  std::atomic<bool> go{false};
  std::vector<std::thread> ts;
  Clock::time_point t0;
  for (int i = 0; i < clients; ++i) {
    ts.emplace_back([&] {
      httplib::Client c("127.0.0.1", port);
      c.set_read_timeout(120, 0);
      c.set_keep_alive(true);
      c.set_tcp_nodelay(true);
      ready++;
      while (!go) std::this_thread::yield();
      while (since(t0) < duration) {
        auto r = c.Post("/v1/render", body, "application/json");
        if (r && r->status == 200) done++;
        else failed++;
      }
    });
  }
  while (ready < clients) std::this_thread::yield();
  t0 = Clock::now();
  go = true;
  for (auto& t : ts) t.join();
  const double wall = since(t0);
  *failures = failed;
  return done / wall;
}

bool sweep_wall(httplib::Client& c, int jobs);

/// A threads × sampler × seed sweep of 128x128 renders of cornell-bunny
/// (POST /v1/batches): the wall time from the POST to the last job's end
/// against the sum of the jobs' render seconds plus one build (the first
/// job's; the others reuse it). What is left is the service's own cost
/// between jobs: queue, EXR and preview encodes, status updates.
bool sweep_wall(const server::ServerOptions& opt, int jobs) {
  server::RenderServer srv(opt);  // its own, so the sweep's first job builds
  const int port = srv.bind();
  std::thread serving([&] { srv.run(); });
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(300, 0);
  const bool ok = sweep_wall(c, jobs);
  srv.shutdown();
  serving.join();
  return ok;
}

bool sweep_wall(httplib::Client& c, int jobs) {
  const int seeds = std::max(1, jobs / 8);
  nlohmann::json seed_list = nlohmann::json::array();
  for (int i = 1; i <= seeds; ++i) seed_list.push_back(i);
  const nlohmann::json body = {
      {"scene", {{"name", "cornell-bunny"}}},
      {"config", {{"width", 128}, {"height", 128}}},
      {"sweep",
       {{"threads", {1, 2}}, {"sampler", {"halton-owen", "sobol-owen", "independent", "halton-permute"}}, {"seed", seed_list}}}};
  // The scene loaded (by a render with another accel): the sweep's own build is left to its first job.
  const nlohmann::json warm = {{"scene", {{"name", "cornell-bunny"}}},
                               {"config", {{"width", 8}, {"height", 8}, {"spp", 1}, {"accel", "bvh4"}}}};
  (void)c.Post("/v1/render", warm.dump(), "application/json");
  const auto t0 = Clock::now();
  auto r = c.Post("/v1/batches", body.dump(), "application/json");
  if (!r || r->status != 202) {
    std::fprintf(stderr, "sweep refused: %s\n", r ? r->body.c_str() : "no answer");
    return false;
  }
  const std::string url = nlohmann::json::parse(r->body)["status_url"];
  nlohmann::json report;
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    auto s = c.Get(url.c_str());
    if (!s || s->status != 200) {
      std::fprintf(stderr, "sweep status failed\n");
      return false;
    }
    report = nlohmann::json::parse(s->body);
    if (report["state"] != "queued" && report["state"] != "running") break;
  }
  const double wall = since(t0);
  double render = 0.0, build_first = 0.0, build_all = 0.0;
  int cached = 0;
  for (const nlohmann::json& j : report["jobs"]) {
    if (j["state"] != "done") {
      std::fprintf(stderr, "a sweep job ended %s\n", j["state"].get<std::string>().c_str());
      return false;
    }
    const nlohmann::json& st = j["stats"];
    render += st["render_seconds"].get<double>();
    build_all += st["build_seconds"].get<double>();
    if (st["accel_cached"] == true) ++cached;
    else build_first = std::max(build_first, st["build_seconds"].get<double>());
  }
  const size_t n = report["jobs"].size();
  std::printf("\nsweep of %zu jobs (threads 1, 2 x 4 samplers x %d seeds), cornell-bunny 128x128, default spp:\n", n, seeds);
  std::printf("  wall, POST to the last job's end      %8.3f s\n", wall);
  std::printf("  sum of render_seconds                 %8.3f s\n", render);
  std::printf("  build of the first job                %8.3f s  (%d of %zu jobs reused it; all builds %.3f s)\n",
              build_first, cached, n, build_all);
  std::printf("  wall / (renders + one build)          %8.4f\n", wall / (render + build_first));
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : ""; };
    if (s == "--scenes") a.scenes = next();
    else if (s == "--target-seconds") a.target_seconds = std::atof(next());
    else if (s == "--pairs") a.pairs = std::max(1, std::atoi(next()));
    else if (s == "--duration") a.duration = std::atof(next());
    else if (s == "--sweep-jobs") a.sweep_size = std::max(8, std::atoi(next()));
    else {
      std::fprintf(stderr, "usage: tessera_service_bench [--scenes DIR] [--target-seconds S] [--pairs N] [--duration S] [--sweep-jobs N]\n");
      return 2;
    }
  }

  server::ServerOptions opt;
  opt.port = 0;
  opt.scenes_dir = a.scenes;
  opt.http_threads = 40;  // every client of the 32-client run gets a worker
  opt.max_queue = 256;
  server::RenderServer srv(opt);
  const int port = srv.bind();
  std::thread serving([&] { srv.run(); });
  server::ServerOptions no_cache_opt = opt;
  no_cache_opt.scene_cache_bytes = 0;
  server::RenderServer no_cache(no_cache_opt);
  const int no_cache_port = no_cache.bind();
  std::thread serving_no_cache([&] { no_cache.run(); });

  // --- 1. one ~1 s render: service vs library ------------------------------
  const Scene scene = load_gltf_file(a.scenes + "/cornell-bunny.gltf");
  ArenaPool pool;
  RenderConfig cfg;
  cfg.threads = 1;
  cfg.spp = {1, 1};
  cfg.width = cfg.height = 64;
  double last_inner = 0.0;  // build + render seconds of the last library call
  auto library = [&](bool encode) {
    const auto t0 = Clock::now();
    RenderResult r = render_scene(pool, scene, cfg);
    if (encode) (void)encode_exr(r.film.image(), film_exr_options(r.stats, cfg));
    last_inner = r.stats.build_seconds + r.stats.render_seconds;
    return since(t0);
  };
  // Grow the image until one render takes about the target time (a render
  // has fixed costs, the BVH build above all, so iterate; take the faster of
  // two timings against the noise of a shared machine).
  cfg.width = cfg.height = 128;
  for (int k = 0; k < 8; ++k) {
    const double t = std::min(library(true), library(true));
    if (std::abs(t / a.target_seconds - 1.0) < 0.08) break;
    const double scale = std::sqrt(std::clamp(a.target_seconds / std::max(t, 1e-3), 0.25, 4.0));
    cfg.width = cfg.height = std::clamp(int(cfg.width * scale), 32, 2048);
  }
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(300, 0);
  c.set_keep_alive(true);
  c.set_tcp_nodelay(true);
  const std::string body = nlohmann::json{{"scene", {{"name", "cornell-bunny"}}}, {"config", cfg.to_json()}}.dump();
  (void)c.Post("/v1/render", body, "application/json");  // warm the scene cache, as the library side has its scene loaded
  // Each round runs the three in a rotated order, so neither side always
  // goes first. Besides wall times, the part outside build + render (the
  // render's own stats) is kept: on a loaded machine the render time
  // wanders by more than the service costs, the rest does not.
  std::vector<double> lib, lib_render, svc, lib_outside, svc_outside;
  for (int i = 0; i < a.pairs; ++i) {
    for (int k = 0; k < 3; ++k) {
      switch ((i + k) % 3) {
        case 0: lib_render.push_back(library(false)); break;
        case 1:
          lib.push_back(library(true));
          lib_outside.push_back(lib.back() - last_inner);
          break;
        case 2: {
          const auto t0 = Clock::now();
          auto r = c.Post("/v1/render", body, "application/json");
          svc.push_back(since(t0));
          if (!r || r->status != 200) {
            std::fprintf(stderr, "service render failed\n");
            return 1;
          }
          const nlohmann::json st = nlohmann::json::parse(r->get_header_value("X-Tessera-Stats"));
          svc_outside.push_back(svc.back() - st["build_seconds"].get<double>() - st["render_seconds"].get<double>());
          break;
        }
      }
    }
  }
  const double ml = median(lib), ms = median(svc), mr = median(lib_render);
  std::printf("service overhead, cornell-bunny %dx%d, spp 1, 1 thread, %d rounds (medians):\n", cfg.width, cfg.height, a.pairs);
  std::printf("  library render_scene                 %8.4f s\n", mr);
  std::printf("  library render_scene + encode_exr    %8.4f s\n", ml);
  std::printf("  POST /v1/render (EXR back)           %8.4f s\n", ms);
  std::printf("  ratio service / library (+encode)    %8.4f\n", ms / ml);
  std::printf("  ratio service / library render only  %8.4f\n", ms / mr);
  std::printf("  outside build+render: library %.2f ms (EXR encode), service %.2f ms (HTTP, JSON, queue, encode, transfer)\n",
              1e3 * median(lib_outside), 1e3 * median(svc_outside));
  std::printf("  ratio from those: (library + service extra) / library = %.4f\n\n",
              (ml + median(svc_outside) - median(lib_outside)) / ml);

  // --- 2. requests/s for tiny renders ----------------------------------------
  auto tiny = [](const nlohmann::json& scene, const char* sampler) {
    const nlohmann::json cfg = {{"width", 16}, {"height", 16}, {"spp", 1}, {"threads", 1}, {"sampler", sampler}};
    return nlohmann::json{{"scene", scene}, {"config", cfg}}.dump();
  };
  const nlohmann::json box = {{"gltf", tiny_scene()}}, bunny = {{"name", "cornell-bunny"}};
  const std::string bodies[] = {tiny(box, "halton-owen"), tiny(box, "independent"), tiny(bunny, "halton-owen")};
  std::printf("requests/s, 16x16 1 spp renders, %.1f s per point:\n", a.duration);
  std::printf("  clients   box, halton-owen   box, independent   cornell-bunny, halton-owen   the same, no scene cache\n");
  for (int clients : {1, 8, 32}) {
    double rate[4];
    int failures = 0;
    for (int b = 0; b < 4; ++b) {
      int f = 0;
      rate[b] = throughput(b < 3 ? port : no_cache_port, bodies[std::min(b, 2)], clients, a.duration, &f);
      failures += f;
    }
    std::printf("  %7d   %16.1f   %16.1f   %26.1f   %24.1f%s\n", clients, rate[0], rate[1], rate[2], rate[3],
                failures ? "   (some requests failed)" : "");
    std::fflush(stdout);
  }

  // --- 3. a sweep's wall time against its renders ---------------------------
  if (!sweep_wall(opt, a.sweep_size)) return 1;

  srv.shutdown();
  serving.join();
  no_cache.shutdown();
  serving_no_cache.join();
  return 0;
}
