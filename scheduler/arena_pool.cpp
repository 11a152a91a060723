#include "scheduler/arena_pool.h"

#include <thread>

namespace tessera {

tbb::task_arena& ArenaPool::get(int threads) {
  std::lock_guard lock(mu_);
  const int hw = int(std::thread::hardware_concurrency());
  if (threads > hw && threads > parallelism_limit_) {
    parallelism_ = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
    parallelism_limit_ = threads;
  }
  auto& a = arenas_[threads];
  if (!a) {
    // One slot is reserved for the thread that calls execute(): it renders too.
    a = std::make_unique<tbb::task_arena>(threads, 1);
    a->initialize();
  }
  return *a;
}

}  // namespace tessera
