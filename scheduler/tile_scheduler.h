#pragma once
/// Runs a list of tiles on a oneTBB arena of exactly `threads` slots. Tiles
/// are handed out in list order from one shared counter (a dynamic queue:
/// each thread takes the next tile when it finishes one), so the tile order
/// chosen by the config is the order work starts in. Counters live per
/// thread and are merged once; cancellation is checked between tiles.
#include "scheduler/arena_pool.h"
#include "render/tile.h"
#include "accel/trace_counters.h"

#include <atomic>
#include <functional>
#include <vector>

namespace tessera {

/// Set from any thread to stop a render; the tile loop stops within one tile.
struct CancelToken {
  std::atomic<bool> cancelled{false};
  void cancel() { cancelled.store(true, std::memory_order_relaxed); }
  [[nodiscard]] bool is_cancelled() const { return cancelled.load(std::memory_order_relaxed); }
};

/// Called after each tile with (tiles done, tiles total); from render threads,
/// so it must be thread-safe and cheap.
using ProgressFn = std::function<void(size_t done, size_t total)>;

/// What one tile cost, for load-balance reports and scaling projections.
struct TileRecord {
  int thread = -1;  ///< arena slot that rendered it; −1 if never run (cancelled)
  double seconds = 0.0;
  /// The rendering thread's CPU time for the tile: unlike `seconds` it leaves
  /// out time the thread was preempted, so projections from it survive a
  /// machine shared with other work.
  double cpu_seconds = 0.0;
  uint64_t rays = 0;
};

struct ScheduleResult {
  TraceCounters counters;
  double seconds = 0.0;  ///< wall time of the tile loop
  std::vector<TileRecord> tiles;        ///< by tile index
  std::vector<double> thread_busy_seconds;  ///< by arena slot
  std::vector<size_t> thread_tiles;        ///< tiles per arena slot
  int threads_used = 0;  ///< slots that rendered at least one tile
  bool cancelled = false;
  size_t tiles_cut = 0;  ///< tiles the render function left out (RenderSession: past a time limit)
};

using TileFn = std::function<void(size_t tile_index, TraceCounters& counters)>;

class TileScheduler {
 public:
  explicit TileScheduler(ArenaPool& pool) : pool_(pool) {}

  ScheduleResult run(size_t tile_count, int threads, const TileFn& render_tile, const ProgressFn& progress = {},
                     const CancelToken* cancel = nullptr);

 private:
  ArenaPool& pool_;
};

}  // namespace tessera
