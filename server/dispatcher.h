#pragma once
/// The one job queue and the one thread that renders. The queue runs the
/// highest priority first, in acceptance order within a priority. Jobs run
/// one at a time, each in the process's long-lived oneTBB arena for its
/// thread count (ArenaPool), so a job's `threads` is exactly the
/// parallelism it gets and no two renders compete for cores. HTTP threads
/// only submit, cancel, reprioritise and wait. A job on a scene rendered
/// before reuses its accel and light table from the prepared-scene cache.
/// A render that fails for a reason other than its input is tried again,
/// up to the job's max_attempts. Every state change reaches the job store
/// (and so the job database) before the next job starts.
#include "scheduler/arena_pool.h"
#include "scheduler/prepared_scene.h"
#include "server/frame_renderer.h"
#include "server/job.h"
#include "server/job_store.h"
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

  /// `load` loads a queued job's request when it starts (accepted jobs hold
  /// their checked request, jobs read back from the database their stored
  /// one), on the dispatcher's thread; `cache`: where jobs find their
  /// scenes' accels and light tables built before, and leave them;
  /// `render`: how a job's frame is rendered (here, or across MPI ranks).
  Dispatcher(Metrics& metrics, JobStore& store, RequestLoader load, size_t max_queue, PreparedSceneCache& cache,
             FrameRenderer render = render_here);
  ~Dispatcher();  ///< shutdown(Cancel) if not done yet
  Dispatcher(const Dispatcher&) = delete;
  Dispatcher& operator=(const Dispatcher&) = delete;

  /// Whether `n` more jobs fit under --max-queue now.
  [[nodiscard]] bool has_room(size_t n) const;
  /// Queues all of `jobs` or none (a batch is accepted whole). `recovered`:
  /// jobs read back from the database, queued whatever the limit (they were
  /// accepted before) and already counted in the metrics.
  [[nodiscard]] Submit submit(const std::vector<std::shared_ptr<Job>>& jobs, bool recovered = false);
  /// Cancels a queued job at once or asks a running one to stop (within one
  /// tile); false when the job already finished.
  bool cancel(const std::shared_ptr<Job>& job);
  /// Gives a queued job a new priority and its new place; false when it is
  /// no longer queued.
  bool reprioritize(const std::shared_ptr<Job>& job, int priority);
  [[nodiscard]] size_t queue_length() const;
  /// Refuses new jobs; then Cancel: cancels the queue and the running job;
  /// Finish: renders what is queued; Requeue: leaves durable jobs queued
  /// (the running one given back its attempt) for the next start and
  /// cancels the rest. Returns when the thread has ended.
  void shutdown(ShutdownMode mode);

 private:
  void run();
  void run_job(const std::shared_ptr<Job>& job);
  void enqueue(const std::shared_ptr<Job>& job);  // with mu_ held: in priority order
  void persist(const Job& job);                   // the store's write; a failure is logged, not fatal

  Metrics& metrics_;
  JobStore& store_;
  const RequestLoader load_;
  const size_t max_queue_;
  ArenaPool pool_;  ///< used by the dispatcher thread only
  PreparedSceneCache& cache_;
  const FrameRenderer render_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::shared_ptr<Job>> queue_;
  std::shared_ptr<Job> running_;
  bool stopping_ = false;
  ShutdownMode mode_ = ShutdownMode::Cancel;
  std::thread thread_;
};

}  // namespace tessera::server
