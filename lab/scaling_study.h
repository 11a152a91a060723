#pragma once
/// `tessera scale`: the same render at several thread counts, checked to be
/// bit-identical, with speed-up, load balance, and a projection past this
/// machine by simulating the dynamic tile queue (schedule_sim.h) over the
/// tile costs the single-thread run recorded.
#include "scheduler/arena_pool.h"
#include "render/error_metrics.h"
#include "render/film.h"
#include "render/render_config.h"
#include "scene/scene.h"

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

namespace tessera {

struct ScalingRun {
  int threads = 0;
  double seconds = 0.0;  ///< render (tile loop) seconds, the fastest of the repeats
  uint64_t rays = 0;
  std::vector<double> busy;      ///< per thread: CPU seconds of its tiles, of the fastest repeat
  std::vector<size_t> tiles;     ///< per thread
  std::vector<double> tile_costs;  ///< per tile in tile order: CPU seconds, least over the repeats
  /// CPU seconds the process got per wall second during the render: below
  /// `threads` when other processes share the cores (then speed-up cannot follow).
  double cpu_cores = 0.0;
  FilmDiff difference;        ///< against the first run's film
  // Derived (fill_derived):
  double speedup = 1.0, efficiency = 1.0, mrays_per_second = 0.0;
  double imbalance = 1.0;  ///< busiest thread's CPU busy time / the mean
  size_t tiles_min = 0, tiles_max = 0;
};

struct ProjectionRow {
  int threads = 0;
  double greedy_seconds = 0.0;  ///< the dynamic queue in the config's tile order
  double lpt_seconds = 0.0;     ///< longest tile first
  double bound_seconds = 0.0;   ///< max(work / threads, largest tile)
  double greedy_efficiency = 0.0, lpt_efficiency = 0.0;
  size_t tiles_min = 0, tiles_max = 0;  ///< per thread, dynamic queue
  double imbalance = 1.0;               ///< busiest thread / mean, dynamic queue
};

/// A measured run against the model's prediction for it. The model replays
/// tile CPU costs, so it predicts the wall time of threads that each have a
/// core; `cores_got` says how far the measured run was from that.
struct ModelCheck {
  int threads = 0;
  double measured = 0.0;       ///< wall seconds
  double cores_got = 0.0;      ///< CPU seconds per wall second the process got
  double predicted = 0.0;      ///< from the baseline run's tile costs (the projection's model)
  double predicted_own = 0.0;  ///< from this run's own tile costs: the queue model alone
  double cost_ratio = 1.0;     ///< this run's total tile CPU / the baseline's (sharing caches, memory, turbo)
  /// The prediction stretched by the share of a core each thread got
  /// (cores_got / threads): what a fair-share scheduler does to a run on a
  /// busy machine. Equals `predicted` when every thread had its own core.
  [[nodiscard]] double predicted_adjusted() const {
    return cores_got > 0.0 ? predicted * std::max(1.0, double(threads) / cores_got) : predicted;
  }
  [[nodiscard]] double error() const { return predicted / measured - 1.0; }
  [[nodiscard]] double error_adjusted() const { return predicted_adjusted() / measured - 1.0; }
  [[nodiscard]] double error_own() const { return predicted_own / measured - 1.0; }
};

struct QueueOverhead {
  double per_tile = 0.0;  ///< seconds the queue costs per tile (empty tiles, one thread)
  double startup = 0.0;   ///< seconds to enter the arena and start the threads
};

struct ScalingReport {
  /// The one build of the accel and light table that every run reuses:
  /// apart from the runs' seconds, so it never enters a speed-up.
  double build_seconds = 0.0;
  std::vector<ScalingRun> runs;
  bool all_identical = true;
  QueueOverhead overhead;
  size_t tile_count = 0;
  std::vector<ProjectionRow> projection;
  std::vector<ModelCheck> checks;
};

using LogFn = std::function<void(const std::string&)>;

/// Measures the queue's own cost with empty tiles on one thread.
[[nodiscard]] QueueOverhead measure_queue_overhead(ArenaPool& pool, size_t tiles);

/// Renders `cfg` at each thread count (the first is the baseline; repeats:
/// the fastest of so many runs counts), then projects to `projected` threads.
[[nodiscard]] ScalingReport run_scaling(ArenaPool& pool, const Scene& scene, const RenderConfig& cfg,
                                        const std::vector<int>& threads, const std::vector<int>& projected,
                                        int repeats = 1, const LogFn& log = {});

/// Projection of one set of tile costs (CPU seconds, in scheduling order).
[[nodiscard]] ProjectionRow project(const std::vector<double>& tile_costs, int threads, const QueueOverhead& o);

struct TileLayoutRun {
  int tile_size = 0;
  TileOrder order = TileOrder::RowMajor;
  int threads = 0;
  size_t tiles = 0;
  double seconds = 0.0;
  FilmDiff difference;  ///< against the first layout's film (tiles never change the image)
  std::vector<ProjectionRow> projection;  ///< from this layout's own tile costs
  /// From the tile costs measured with the first order of this tile size,
  /// replayed in this order: the order's effect on the schedule alone, free
  /// of run-to-run noise in the costs.
  std::vector<ProjectionRow> projection_same_costs;
};

/// Renders `cfg` with every tile size × order at cfg's thread count.
[[nodiscard]] std::vector<TileLayoutRun> compare_tile_layouts(ArenaPool& pool, const Scene& scene,
                                                              const RenderConfig& cfg, const std::vector<int>& sizes,
                                                              const std::vector<TileOrder>& orders,
                                                              const std::vector<int>& projected, int repeats = 1,
                                                              const LogFn& log = {});

/// 1, 2, 4, … up to and including `max` (max itself added when not a power of two).
[[nodiscard]] std::vector<int> doubling_up_to(int max);

}  // namespace tessera
