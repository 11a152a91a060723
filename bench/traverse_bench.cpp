#include "bench/traverse_bench.h"

#include "accel/accel.h"
#include "bench/bench_util.h"
#include "lab/moller_test.h"

#if defined(TESSERA_HAVE_EMBREE)
#include "bench/embree_tracer.h"
#endif

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

namespace tessera::bench {
namespace {

using Clock = std::chrono::steady_clock;

struct Result {
  bool hit;
  float t;
};

/// Hit/miss and closest-t disagreements of `r` against `ref`; `rel_tol` is
/// the relative tolerance on t.
nlohmann::json compare(const std::vector<Result>& ref, const std::vector<Result>& r, bool closest, double rel_tol) {
  size_t hit_miss = 0, t_diff = 0;
  double max_rel = 0.0;
  for (size_t i = 0; i < ref.size(); ++i) {
    if (ref[i].hit != r[i].hit) {
      ++hit_miss;
      continue;
    }
    if (!closest || !ref[i].hit) continue;
    const double rel = std::abs(double(ref[i].t) - double(r[i].t)) / std::max(1e-30, std::abs(double(ref[i].t)));
    max_rel = std::max(max_rel, rel);
    if (rel > rel_tol) ++t_diff;
  }
  return {{"hit_miss", hit_miss}, {"t", t_diff}, {"max_rel_t", max_rel}, {"t_tolerance", rel_tol}};
}

struct Config {
  AccelType type;
  TlasMode tlas;
  std::unique_ptr<Accel> accel;
  std::unique_ptr<MollerAccel> moller;  ///< set instead of `accel` for the Möller–Trumbore row
  AccelInfo moller_info;
  std::vector<double> seconds;
  std::vector<Result> results;
  double build_seconds = 0.0;
  TraceCounters counters;  ///< of the last run
};

/// Rays per interleaving chunk: every config runs one chunk in turn, so load
/// from other processes falls on all of them alike.
constexpr size_t kChunk = 8192;

/// One timed pass of `accel` over rays [begin, end), in thread CPU seconds
/// (not inlined, so callgrind --toggle-collect='*time_accel*' sees exactly
/// the timed loop).
template <class A>
[[gnu::noinline]] double time_accel(const A& accel, const std::vector<RecordedRay>& rays, size_t begin, size_t end,
                                    bool closest, std::vector<Result>& results, TraceCounters& tc) {
  const double t0 = thread_cpu_seconds();
  for (size_t i = begin; i < end; ++i) {
    Ray r(rays[i].origin, rays[i].direction, rays[i].tmax);
    if (closest) {
      SurfaceHit h;
      const bool hit = accel.intersect(r, h, tc);
      results[i] = {hit, hit ? r.tmax : 0.0f};
    } else {
      results[i] = {accel.occluded(r, tc), 0.0f};
    }
  }
  return thread_cpu_seconds() - t0;
}

#if defined(TESSERA_HAVE_EMBREE)
/// The same for Embree (callgrind --toggle-collect='*time_embree*').
[[gnu::noinline]] double time_embree(const EmbreeTracer& embree, const std::vector<RecordedRay>& rays, size_t begin,
                                     size_t end, bool closest, std::vector<Result>& results) {
  const double t0 = thread_cpu_seconds();
  for (size_t i = begin; i < end; ++i) {
    float t = 0.0f;
    const bool hit = closest ? embree.intersect(rays[i], t) : embree.occluded(rays[i]);
    results[i] = {hit, hit && closest ? t : 0.0f};
  }
  return thread_cpu_seconds() - t0;
}
#endif

}  // namespace

bool embree_compiled_in() {
#if defined(TESSERA_HAVE_EMBREE)
  return true;
#else
  return false;
#endif
}

nlohmann::json run_traverse_bench(const std::string& scene_path, const Scene& scene, const TraverseOptions& opt) {
  using nlohmann::json;
  const std::vector<RecordedRay> rays = record_rays(scene, opt.cfg, opt.kind, opt.count);
  if (!opt.save_rays.empty()) save_rays(opt.save_rays, rays);
  const bool closest = opt.kind != RayKind::Shadow;
  const size_t n = rays.size();

  std::vector<Config> configs;
  for (AccelType a : opt.accels)
    for (TlasMode m : opt.tlas) {
      Config c{a, m, nullptr, nullptr, {}, {}, std::vector<Result>(n), 0.0, {}};
      const auto t0 = Clock::now();
      c.accel = std::make_unique<Accel>(scene, m, a);
      c.build_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      configs.push_back(std::move(c));
    }
  if (opt.moller)
    for (TlasMode m : opt.tlas) {
      Config c{AccelType::Bvh8, m, nullptr, nullptr, {}, {}, std::vector<Result>(n), 0.0, {}};
      c.moller_info.accel = AccelType::Bvh8;
      c.moller_info.isa = BestIsa<8>::name;
      const auto t0 = Clock::now();
      c.moller = std::make_unique<MollerAccel>(scene, m, c.moller_info);
      c.moller_info.build_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      configs.push_back(std::move(c));
    }

#if defined(TESSERA_HAVE_EMBREE)
  std::unique_ptr<EmbreeTracer> embree;
  if (opt.embree != "off") {
    const bool flat = opt.embree == "flat" || (opt.embree == "auto" && scene.instanced_triangle_count() <= 20'000'000);
    embree = std::make_unique<EmbreeTracer>(scene, flat ? EmbreeTracer::Layout::Flat : EmbreeTracer::Layout::Instanced);
  }
  std::vector<double> embree_seconds;
  std::vector<Result> embree_results(n);
#endif

  // Runs interleave the configs chunk by chunk, so a slow spell on a shared
  // machine hits all of them alike; each config's figure is its median run.
  {
    RendererFpMode fp;
    for (int run = 0; run < opt.runs; ++run) {
      for (Config& c : configs) {
        c.seconds.push_back(0.0);
        c.counters = TraceCounters{};
      }
#if defined(TESSERA_HAVE_EMBREE)
      if (embree) embree_seconds.push_back(0.0);
#endif
      for (size_t begin = 0; begin < n; begin += kChunk) {
        const size_t end = std::min(n, begin + kChunk);
        for (Config& c : configs)
          c.seconds.back() += c.accel ? time_accel(*c.accel, rays, begin, end, closest, c.results, c.counters)
                                      : time_accel(*c.moller, rays, begin, end, closest, c.results, c.counters);
#if defined(TESSERA_HAVE_EMBREE)
        if (embree) embree_seconds.back() += time_embree(*embree, rays, begin, end, closest, embree_results);
#endif
      }
    }
  }

  json out;
  out["scene"] = scene_path;
  out["rays"] = ray_kind_name(opt.kind);
  out["count"] = n;
  out["runs"] = opt.runs;
  out["threads"] = 1;
  out["clock"] = "thread CPU time";
  out["cpu"] = cpu_model();
  out["query"] = closest ? "closest" : "any";
  out["record_config"] = opt.cfg.to_json();
  double embree_mrays = 0.0;
#if defined(TESSERA_HAVE_EMBREE)
  if (embree) {
    const double s = median(embree_seconds);
    embree_mrays = s > 0 ? double(n) / s * 1e-6 : 0.0;
    size_t hits = 0;
    for (const Result& r : embree_results) hits += r.hit;
    out["embree"] = {{"version", EmbreeTracer::version()},
                     {"layout", embree->layout() == EmbreeTracer::Layout::Flat ? "flat" : "instanced"},
                     {"build_ms", embree->build_seconds() * 1e3},
                     {"seconds_median", s},
                     {"seconds_runs", embree_seconds},
                     {"mrays_per_second", embree_mrays},
                     {"hits", hits}};
    // Embree's test is not watertight and rounds differently: reported, not required to be 0.
    if (!configs.empty()) out["embree"]["disagreement_vs_first"] = compare(configs[0].results, embree_results, closest, 1e-4);
  }
#endif
  json list = json::array();
  const double first_mrays =
      configs.empty() ? 0.0 : double(n) / std::max(1e-12, median(configs[0].seconds)) * 1e-6;
  for (const Config& c : configs) {
    const AccelInfo& info = c.accel ? c.accel->info() : c.moller_info;
    const double s = median(c.seconds);
    const double mrays = s > 0 ? double(n) / s * 1e-6 : 0.0;
    size_t hits = 0;
    for (const Result& r : c.results) hits += r.hit;
    json e{{"accel", std::string(accel_type_name(c.type)) + (c.moller ? "-moller" : "")},
           {"triangle_test", c.moller ? MollerTest::name : WatertightTest::name},
           {"isa", info.isa},
           {"tlas_mode", tlas_mode_name(c.tlas)},
           {"tlas", info.tlas_used ? "on" : "off"},
           {"tlas_reason", info.tlas_reason},
           {"seconds_median", s},
           {"seconds_runs", c.seconds},
           {"mrays_per_second", mrays},
           {"ratio_vs_first", first_mrays > 0 ? mrays / first_mrays : 0.0},
           {"hits", hits},
           {"box_tests_per_ray", double(c.counters.box_tests) / double(std::max<size_t>(1, n))},
           {"triangle_tests_per_ray", double(c.counters.triangle_tests) / double(std::max<size_t>(1, n))},
           {"build_ms", info.build_seconds * 1e3},
           {"blas_build_ms", info.blas_build_seconds * 1e3},
           {"nodes", info.bvh_nodes},
           {"blas_leaves", info.bvh_leaves},
           {"bytes_per_triangle", info.bytes_per_triangle()},
           {"accel_bytes", info.memory_bytes},
           {"disagreement_vs_first", compare(configs[0].results, c.results, closest, c.moller ? 1e-4 : 1e-6)}};
    if (embree_mrays > 0) e["ratio_vs_embree"] = mrays / embree_mrays;
    list.push_back(e);
  }
  out["accels"] = list;
  return out;
}

std::string traverse_table(const nlohmann::json& j) {
  std::string s;
  char buf[400];
  std::snprintf(buf, sizeof buf, "%s: %zu %s rays (%s hit), 1 thread, median of %d runs, %s\n",
                j["scene"].get<std::string>().c_str(), j["count"].get<size_t>(), j["rays"].get<std::string>().c_str(),
                j["query"].get<std::string>().c_str(), j["runs"].get<int>(), j["cpu"].get<std::string>().c_str());
  s += buf;
  std::snprintf(buf, sizeof buf, "%-12s %-7s %-5s %9s %8s %8s %9s %8s %8s %10s\n", "accel", "isa", "tlas", "Mrays/s",
                "vs 1st", "vs embree", "build ms", "B/tri", "hits", "disagree");
  s += buf;
  for (const auto& e : j["accels"]) {
    const auto& d = e["disagreement_vs_first"];
    std::snprintf(buf, sizeof buf, "%-12s %-7s %-5s %9.3f %8.3f %9s %9.2f %8.1f %8zu %5zu/%-4zu\n",
                  e["accel"].get<std::string>().c_str(), e["isa"].get<std::string>().c_str(),
                  e["tlas"].get<std::string>().c_str(), e["mrays_per_second"].get<double>(),
                  e["ratio_vs_first"].get<double>(),
                  e.contains("ratio_vs_embree") ? std::to_string(e["ratio_vs_embree"].get<double>()).substr(0, 5).c_str() : "-",
                  e["build_ms"].get<double>(), e["bytes_per_triangle"].get<double>(), e["hits"].get<size_t>(),
                  d["hit_miss"].get<size_t>(), d["t"].get<size_t>());
    s += buf;
  }
  if (j.contains("embree")) {
    const auto& e = j["embree"];
    const auto& d = e["disagreement_vs_first"];
    std::snprintf(buf, sizeof buf, "%-12s %-7s %-5s %9.3f %8s %9s %9.2f %8s %8zu %5zu/%-4zu  (Embree %s, %s)\n",
                  "embree", "native", "-", e["mrays_per_second"].get<double>(), "", "1", e["build_ms"].get<double>(),
                  "-", e["hits"].get<size_t>(), d["hit_miss"].get<size_t>(), d["t"].get<size_t>(),
                  e["version"].get<std::string>().c_str(), e["layout"].get<std::string>().c_str());
    s += buf;
  }
  s += "disagree = hit/miss / closest-t differences against the first row (Embree and Moller: t tolerance 1e-4)\n";
  return s;
}

}  // namespace tessera::bench
