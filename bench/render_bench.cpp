#include "bench/render_bench.h"

#include "scheduler/arena_pool.h"
#include "bench/bench_util.h"
#include "scheduler/render_scene.h"

#include <cstdio>

namespace tessera::bench {

nlohmann::json run_render_bench(const std::string& scene_path, const Scene& scene, const RenderBenchOptions& opt) {
  using nlohmann::json;
  std::vector<SamplerType> samplers = opt.samplers;
  if (samplers.empty()) samplers.push_back(opt.cfg.sampler);
  struct Row {
    AccelType accel;
    SamplerType sampler;
    std::vector<double> seconds;      ///< wall
    std::vector<double> cpu_seconds;  ///< process CPU time around the render
    double mrays = 0.0;
    uint64_t rays = 0;
  };
  std::vector<Row> rows;
  for (AccelType a : opt.accels)
    for (SamplerType s : samplers) rows.push_back({a, s, {}, {}, 0.0, 0});
  ArenaPool pool;
  for (int run = 0; run < opt.runs; ++run)
    for (Row& r : rows) {
      RenderConfig cfg = opt.cfg;
      cfg.accel = r.accel;
      cfg.sampler = r.sampler;
      const double c0 = process_cpu_seconds();
      const RenderResult res = render_scene(pool, scene, cfg);
      r.cpu_seconds.push_back(process_cpu_seconds() - c0);
      r.seconds.push_back(res.stats.render_seconds);
      r.mrays = res.stats.mrays_per_second();
      r.rays = res.stats.counters.rays();
    }
  json out{{"scene", scene_path}, {"cpu", cpu_model()}, {"runs", opt.runs}, {"config", opt.cfg.to_json()}};
  json list = json::array();
  // On one thread the ratios use CPU time (build included: it is a few ms
  // of a render of seconds), which a shared machine disturbs far less than
  // the wall clock; with more threads, wall time.
  const bool cpu = opt.cfg.resolved_threads() == 1;
  auto figure = [&](const Row& r) { return median(cpu ? r.cpu_seconds : r.seconds); };
  out["ratio_clock"] = cpu ? "process CPU time" : "wall time";
  for (const Row& r : rows) {
    const double s = median(r.seconds);
    // Ratios against the first accel with the same sampler, and the first sampler with the same accel.
    double base_accel = 0.0, base_sampler = 0.0;
    for (const Row& o : rows) {
      if (o.sampler == r.sampler && base_accel == 0.0) base_accel = figure(o);
      if (o.accel == r.accel && base_sampler == 0.0) base_sampler = figure(o);
    }
    list.push_back({{"accel", accel_type_name(r.accel)},
                    {"sampler", sampler_type_name(r.sampler)},
                    {"render_seconds", s},
                    {"render_seconds_runs", r.seconds},
                    {"cpu_seconds", median(r.cpu_seconds)},
                    {"mrays_per_second", r.mrays},
                    {"rays", r.rays},
                    {"time_vs_first_accel", base_accel > 0 ? figure(r) / base_accel : 0.0},
                    {"time_vs_first_sampler", base_sampler > 0 ? figure(r) / base_sampler : 0.0}});
  }
  out["renders"] = list;
  return out;
}

std::string render_table(const nlohmann::json& j) {
  std::string s;
  char buf[300];
  std::snprintf(buf, sizeof buf, "%s, %dx%d, spp %dx%d, depth %d, %d thread(s), median of %d, %s\n",
                j["scene"].get<std::string>().c_str(), j["config"]["width"].get<int>(), j["config"]["height"].get<int>(),
                j["config"]["spp"][0].get<int>(), j["config"]["spp"][1].get<int>(), j["config"]["max_depth"].get<int>(),
                j["config"]["threads"].get<int>(), j["runs"].get<int>(), j["cpu"].get<std::string>().c_str());
  s += buf;
  std::snprintf(buf, sizeof buf, "%-6s %-15s %10s %8s %9s %12s %14s   (ratios: %s)\n", "accel", "sampler", "render s",
                "CPU s", "Mrays/s", "vs 1st accel", "vs 1st sampler", j["ratio_clock"].get<std::string>().c_str());
  s += buf;
  for (const auto& r : j["renders"]) {
    std::snprintf(buf, sizeof buf, "%-6s %-15s %10.3f %8.3f %9.3f %12.3f %14.3f\n", r["accel"].get<std::string>().c_str(),
                  r["sampler"].get<std::string>().c_str(), r["render_seconds"].get<double>(), r["cpu_seconds"].get<double>(),
                  r["mrays_per_second"].get<double>(), r["time_vs_first_accel"].get<double>(),
                  r["time_vs_first_sampler"].get<double>());
    s += buf;
  }
  return s;
}

}  // namespace tessera::bench
