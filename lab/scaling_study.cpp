#include "lab/scaling_study.h"

#include "scheduler/render_scene.h"
#include "lab/schedule_sim.h"
#include "scheduler/tile_order.h"
#include "scheduler/tile_scheduler.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <numeric>

namespace tessera {
namespace {

double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Measured {
  RenderResult result;
  double cpu_cores = 0.0;
  std::vector<double> tile_costs;
  FilmDiff repeat_difference;  ///< of any repeat against the first
};

/// The fastest of `repeats` renders (a shared machine slows some runs down;
/// the fastest is the least disturbed); each tile's cost is its least CPU
/// time over the repeats, which drops one-off outliers (page faults, a cold
/// cache after preemption). Repeats are compared bit for bit too. Every
/// render reuses `prepared` (the scene's accel and light table, built once
/// per study: a thread count's figures are its tile loop's alone).
Measured measure(ArenaPool& pool, const Scene& scene, const RenderConfig& cfg, int repeats,
                 const std::shared_ptr<const PreparedScene>& prepared) {
  RenderCallbacks cb;
  cb.prepared = prepared;
  cb.prepared_reused = true;
  Measured best;
  Film first;
  for (int r = 0; r < std::max(1, repeats); ++r) {
    const double cpu0 = process_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    RenderResult res = render_scene(pool, scene, cfg, cb);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cores = (process_cpu_seconds() - cpu0) / wall;
    if (r == 0) first = res.film;
    else if (FilmDiff d = compare_films(first, res.film); !d.identical && best.repeat_difference.identical)
      best.repeat_difference = d;
    if (r == 0) {
      for (const TileRecord& t : res.tile_records) best.tile_costs.push_back(t.cpu_seconds);
    } else {
      for (size_t i = 0; i < res.tile_records.size(); ++i)
        best.tile_costs[i] = std::min(best.tile_costs[i], res.tile_records[i].cpu_seconds);
    }
    if (r == 0 || res.stats.render_seconds < best.result.stats.render_seconds) {
      best.result = std::move(res);
      best.cpu_cores = cores;
    }
  }
  return best;
}

void fill_derived(ScalingRun& run, const ScalingRun& base) {
  run.speedup = base.seconds / run.seconds;
  run.efficiency = run.speedup * double(base.threads) / double(run.threads);
  run.mrays_per_second = double(run.rays) / run.seconds * 1e-6;
  const auto [lo, hi] = std::minmax_element(run.tiles.begin(), run.tiles.end());
  run.tiles_min = *lo;
  run.tiles_max = *hi;
  const double mean = std::accumulate(run.busy.begin(), run.busy.end(), 0.0) / double(run.busy.size());
  run.imbalance = mean > 0.0 ? *std::max_element(run.busy.begin(), run.busy.end()) / mean : 1.0;
}

}  // namespace

std::vector<int> doubling_up_to(int max) {
  std::vector<int> v;
  for (int t = 1; t <= max; t *= 2) v.push_back(t);
  if (v.empty() || v.back() != max) v.push_back(std::max(1, max));
  return v;
}

QueueOverhead measure_queue_overhead(ArenaPool& pool, size_t tiles) {
  using Clock = std::chrono::steady_clock;
  TileScheduler sched(pool);
  QueueOverhead o;
  const size_t n = std::max<size_t>(tiles * 16, 4096);
  const TileFn empty = [](size_t, TraceCounters&) {};
  double best_per_tile = 1e30, best_startup = 1e30;
  for (int rep = 0; rep < 5; ++rep) {  // fastest of five: the least disturbed
    const auto t0 = Clock::now();
    (void)sched.run(0, 1, empty);
    best_startup = std::min(best_startup, std::chrono::duration<double>(Clock::now() - t0).count());
    const ScheduleResult r = sched.run(n, 1, empty);
    best_per_tile = std::min(best_per_tile, r.seconds / double(n));
  }
  o.per_tile = best_per_tile;
  o.startup = best_startup;
  return o;
}

ProjectionRow project(const std::vector<double>& tile_costs, int threads, const QueueOverhead& o) {
  ProjectionRow p;
  p.threads = threads;
  const SimulatedSchedule g = simulate_dynamic_queue(tile_costs, threads, o.per_tile);
  const SimulatedSchedule l = simulate_lpt(tile_costs, threads, o.per_tile);
  p.greedy_seconds = o.startup + g.makespan;
  p.lpt_seconds = o.startup + l.makespan;
  p.bound_seconds = o.startup + makespan_lower_bound(tile_costs, threads, o.per_tile);
  // Efficiency against the single-thread time of the same model.
  const double one = o.startup + g.total_work;
  p.greedy_efficiency = one / (double(threads) * p.greedy_seconds);
  p.lpt_efficiency = one / (double(threads) * p.lpt_seconds);
  const auto [lo, hi] = std::minmax_element(g.tiles.begin(), g.tiles.end());
  p.tiles_min = *lo;
  p.tiles_max = *hi;
  const double mean = g.total_work / double(threads);
  p.imbalance = mean > 0.0 ? *std::max_element(g.busy.begin(), g.busy.end()) / mean : 1.0;
  return p;
}

ScalingReport run_scaling(ArenaPool& pool, const Scene& scene, const RenderConfig& cfg, const std::vector<int>& threads,
                          const std::vector<int>& projected, int repeats, const LogFn& log) {
  ScalingReport rep;
  Film first;
  std::vector<double> base_costs;
  const auto prepared = std::make_shared<const PreparedScene>(scene, cfg.tlas, cfg.accel);
  rep.build_seconds = prepared->build_seconds;
  for (const int t : threads) {
    RenderConfig c = cfg;
    c.threads = t;
    Measured m = measure(pool, scene, c, repeats, prepared);
    const RenderStats& st = m.result.stats;
    ScalingRun run;
    run.threads = t;
    run.seconds = st.render_seconds;
    run.rays = st.counters.rays();
    run.tiles = st.thread_tiles;
    run.busy.assign(size_t(t), 0.0);
    for (const TileRecord& tr : m.result.tile_records)
      if (tr.thread >= 0) run.busy[size_t(tr.thread)] += tr.cpu_seconds;
    run.tile_costs = std::move(m.tile_costs);
    run.cpu_cores = m.cpu_cores;
    if (rep.runs.empty()) {
      first = std::move(m.result.film);
      rep.tile_count = st.tiles;
      run.difference = m.repeat_difference;
    } else {
      run.difference = compare_films(first, m.result.film);
      if (run.difference.identical) run.difference = m.repeat_difference;
    }
    rep.all_identical = rep.all_identical && run.difference.identical;
    if (log) log("threads " + std::to_string(t) + ": " + std::to_string(run.seconds) + " s" +
                 (run.difference.identical ? "" : "  IMAGE DIFFERS: " + run.difference.reason));
    rep.runs.push_back(std::move(run));
  }
  for (ScalingRun& r : rep.runs) fill_derived(r, rep.runs.front());

  rep.overhead = measure_queue_overhead(pool, rep.tile_count);
  const std::vector<double>& base = rep.runs.front().tile_costs;
  for (const int t : projected) rep.projection.push_back(project(base, t, rep.overhead));
  for (const ScalingRun& r : rep.runs) {
    if (r.threads == rep.runs.front().threads) continue;
    ModelCheck mc;
    mc.threads = r.threads;
    mc.measured = r.seconds;
    mc.predicted = project(base, r.threads, rep.overhead).greedy_seconds;
    mc.predicted_own = project(r.tile_costs, r.threads, rep.overhead).greedy_seconds;
    mc.cores_got = r.cpu_cores;
    const double own = std::accumulate(r.tile_costs.begin(), r.tile_costs.end(), 0.0);
    const double ref = std::accumulate(base.begin(), base.end(), 0.0);
    mc.cost_ratio = ref > 0.0 ? own / ref : 1.0;
    rep.checks.push_back(mc);
  }
  return rep;
}

std::vector<TileLayoutRun> compare_tile_layouts(ArenaPool& pool, const Scene& scene, const RenderConfig& cfg,
                                                const std::vector<int>& sizes, const std::vector<TileOrder>& orders,
                                                const std::vector<int>& projected, int repeats, const LogFn& log) {
  std::vector<TileLayoutRun> out;
  Film first;
  const QueueOverhead o = measure_queue_overhead(pool, 256);
  const auto prepared = std::make_shared<const PreparedScene>(scene, cfg.tlas, cfg.accel);
  for (const int size : sizes) {
    std::map<std::pair<int, int>, double> first_costs;  // tile origin → CPU cost, first order of this size
    for (const TileOrder order : orders) {
      RenderConfig c = cfg;
      c.tile_size = size;
      c.tile_order = order;
      Measured m = measure(pool, scene, c, repeats, prepared);
      TileLayoutRun run;
      run.tile_size = size;
      run.order = order;
      run.threads = m.result.stats.threads;
      run.tiles = m.result.stats.tiles;
      run.seconds = m.result.stats.render_seconds;
      if (out.empty()) first = std::move(m.result.film);
      else run.difference = compare_films(first, m.result.film);
      if (run.difference.identical) run.difference = m.repeat_difference;
      // Tile costs measured at cfg's thread count: their sum over that count
      // stands in for one thread's time, so the projection stays comparable.
      for (const int t : projected) run.projection.push_back(project(m.tile_costs, t, o));
      const std::vector<Tile> tiles = make_tiles(c.width, c.height, size, order);
      if (first_costs.empty())
        for (size_t i = 0; i < tiles.size(); ++i) first_costs[{tiles[i].x0, tiles[i].y0}] = m.tile_costs[i];
      std::vector<double> replay;
      for (const Tile& t : tiles) replay.push_back(first_costs.at({t.x0, t.y0}));
      for (const int t : projected) run.projection_same_costs.push_back(project(replay, t, o));
      if (log) log("tile " + std::to_string(size) + " " + std::string(tile_order_name(order)) + ": " +
                   std::to_string(run.seconds) + " s");
      out.push_back(std::move(run));
    }
  }
  return out;
}

}  // namespace tessera
