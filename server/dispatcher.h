#pragma once
/// The one job queue and the one thread that renders. Jobs run one at a
/// time, each in the process's long-lived oneTBB arena for its thread count
/// (ArenaPool), so a job's `threads` is exactly the parallelism it gets and
/// no two renders compete for cores. HTTP threads only submit, cancel and
/// wait. A job on a scene rendered before reuses its accel and light table
/// from the prepared-scene cache (same scene object, accel and tlas).
#include "scheduler/arena_pool.h"
#include "scheduler/prepared_scene.h"
#include "server/job.h"
#include "server/server_options.h"

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace tessera::server {

class Dispatcher {
 public:
  enum class Submit { Ok, QueueFull, ShuttingDown };

  /// `scene_cache_bytes`: the prepared-scene cache's budget (0: no reuse).
  Dispatcher(Metrics& metrics, size_t max_queue, size_t scene_cache_bytes);
  ~Dispatcher();  ///< shutdown(Cancel) if not done yet
  Dispatcher(const Dispatcher&) = delete;
  Dispatcher& operator=(const Dispatcher&) = delete;

  /// Queues all of `jobs` or none (a batch is accepted whole).
  [[nodiscard]] Submit submit(const std::vector<std::shared_ptr<Job>>& jobs);
  /// Cancels a queued job at once or asks a running one to stop (within one
  /// tile); false when the job already finished.
  bool cancel(const std::shared_ptr<Job>& job);
  [[nodiscard]] size_t queue_length() const;
  [[nodiscard]] PreparedSceneCache::Stats scene_cache_stats() const { return cache_.stats(); }
  /// Refuses new jobs; Cancel: cancels the queue and the running job;
  /// Finish: renders what is queued. Returns when the thread has ended.
  void shutdown(ShutdownMode mode);

 private:
  void run();

  Metrics& metrics_;
  const size_t max_queue_;
  ArenaPool pool_;  ///< used by the dispatcher thread only
  PreparedSceneCache cache_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::shared_ptr<Job>> queue_;
  std::shared_ptr<Job> running_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace tessera::server
