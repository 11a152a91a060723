#pragma once
/// The process's oneTBB arenas, one per requested thread count, created on
/// first use and kept for the life of the owner (the CLI or the server), so a
/// render never pays for arena creation and `threads` = N runs on exactly N
/// arena slots: the calling thread plus N − 1 workers.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <map>
#include <memory>
#include <mutex>

namespace tessera {

class ArenaPool {
 public:
  ArenaPool() = default;
  ArenaPool(const ArenaPool&) = delete;
  ArenaPool& operator=(const ArenaPool&) = delete;

  /// The arena for `threads` slots. Raises TBB's worker limit when more
  /// threads than cores are asked for (a scaling experiment may want that).
  tbb::task_arena& get(int threads);

 private:
  std::mutex mu_;
  std::map<int, std::unique_ptr<tbb::task_arena>> arenas_;
  std::unique_ptr<tbb::global_control> parallelism_;
  int parallelism_limit_ = 0;
};

}  // namespace tessera
