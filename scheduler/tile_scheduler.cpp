#include "scheduler/tile_scheduler.h"

#include "scheduler/thread_slot.h"

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <chrono>

namespace tessera {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

ScheduleResult TileScheduler::run(size_t tile_count, int threads, const TileFn& render_tile, const ProgressFn& progress,
                                  const CancelToken* cancel) {
  ScheduleResult res;
  res.tiles.resize(tile_count);
  std::vector<ThreadSlot> slots(static_cast<size_t>(threads));
  std::atomic<size_t> next{0};
  std::atomic<size_t> done{0};
  tbb::task_group_context ctx;
  tbb::task_arena& arena = pool_.get(threads);
  // oneTBB hands work to its workers and back inside libtbb, where
  // ThreadSanitizer cannot see it; this atomic states the same
  // happens-before in our code (free on x86), so a TSan build reports only
  // real races. The closures are built before the release, as the workers
  // read them.
  std::atomic<size_t> handoff{0};
  struct Publish {
    std::atomic<size_t>& a;
    ~Publish() { a.fetch_add(1, std::memory_order_release); }
  };

  // One task per slot; each drains the shared tile counter. A task that
  // starts late (or on a thread that already ran one) finds less or no work,
  // which is exactly dynamic scheduling.
  const auto drain = [&](const tbb::blocked_range<int>&) {
    (void)handoff.load(std::memory_order_acquire);
    const Publish publish{handoff};
    const int slot = tbb::this_task_arena::current_thread_index();
    ThreadSlot& ts = slots[size_t(slot)];
    for (;;) {
      if ((cancel && cancel->is_cancelled()) || ctx.is_group_execution_cancelled()) {
        ctx.cancel_group_execution();
        return;
      }
      const size_t i = next.fetch_add(1, std::memory_order_relaxed);
      if (i >= tile_count) return;
      const auto s = Clock::now();
      const double cpu0 = thread_cpu_seconds();
      TraceCounters tc;
      render_tile(i, tc);
      const double cpu = thread_cpu_seconds() - cpu0;
      const double dt = std::chrono::duration<double>(Clock::now() - s).count();
      res.tiles[i] = {slot, dt, cpu, tc.rays()};
      ts.counters += tc;
      ts.busy += dt;
      ts.tiles++;
      const size_t d = done.fetch_add(1, std::memory_order_relaxed) + 1;
      if (progress) progress(d, tile_count);
    }
  };
  const auto run_all = [&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, threads, 1), drain, tbb::simple_partitioner(), ctx);
  };
  handoff.store(1, std::memory_order_release);

  const auto t0 = Clock::now();
  arena.execute(run_all);
  (void)handoff.load(std::memory_order_acquire);
  res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  res.cancelled = (cancel && cancel->is_cancelled()) || ctx.is_group_execution_cancelled();
  for (const ThreadSlot& ts : slots) {
    res.counters += ts.counters;
    res.thread_busy_seconds.push_back(ts.busy);
    res.thread_tiles.push_back(ts.tiles);
    res.threads_used += ts.tiles > 0;
  }
  return res;
}

}  // namespace tessera
