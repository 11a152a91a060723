#pragma once
/// What each render thread of a tile loop keeps for itself (TileScheduler,
/// and rank 0's threads in a frame across MPI ranks), and the clock its
/// tiles' CPU time is read from.
#include "accel/trace_counters.h"

#include <time.h>

#include <cstddef>

namespace tessera {

/// CPU seconds of the calling thread: unlike the wall clock it stops while
/// the thread is preempted.
[[nodiscard]] inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

/// One per arena slot, on its own cache lines so threads never share one.
struct alignas(128) ThreadSlot {
  TraceCounters counters;
  double busy = 0.0;
  size_t tiles = 0;
};

}  // namespace tessera
