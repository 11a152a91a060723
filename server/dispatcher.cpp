#include "server/dispatcher.h"

#include "core/input_error.h"
#include "server/api_error.h"
#include "server/metrics.h"

#include <algorithm>
#include <cstdio>

namespace tessera::server {

Dispatcher::Dispatcher(Metrics& metrics, JobStore& store, RequestLoader load, size_t max_queue, PreparedSceneCache& cache,
                       FrameRenderer render)
    : metrics_(metrics),
      store_(store),
      load_(std::move(load)),
      max_queue_(max_queue),
      cache_(cache),
      render_(std::move(render)),
      thread_([this] { run(); }) {}

Dispatcher::~Dispatcher() { shutdown(ShutdownMode::Cancel); }

void Dispatcher::enqueue(const std::shared_ptr<Job>& job) {
  const int p = job->priority();
  const int64_t seq = job->seq();
  auto at = std::find_if(queue_.begin(), queue_.end(), [&](const std::shared_ptr<Job>& q) {
    const int qp = q->priority();
    return qp < p || (qp == p && q->seq() > seq);
  });
  queue_.insert(at, job);
}

void Dispatcher::persist(const Job& job) {
  try {
    store_.persist(job);
  } catch (const std::exception& e) {
    // The job goes on in memory; its row keeps the last state written, which
    // a restart reads (a running row is queued again).
    std::fprintf(stderr, "tessera serve: job %s: cannot write its state: %s\n", job.id().c_str(), e.what());
  }
}

bool Dispatcher::has_room(size_t n) const {
  std::lock_guard lock(mu_);
  return queue_.size() + n <= max_queue_;
}

Dispatcher::Submit Dispatcher::submit(const std::vector<std::shared_ptr<Job>>& jobs, bool recovered) {
  {
    std::lock_guard lock(mu_);
    if (stopping_) return Submit::ShuttingDown;
    if (!recovered && queue_.size() + jobs.size() > max_queue_) return Submit::QueueFull;
    for (const auto& j : jobs) {
      enqueue(j);
      // Counted here, under the lock, so the dispatcher cannot move a job on first.
      if (!recovered) metrics_.job_state(std::nullopt, JobState::Queued);
    }
  }
  cv_.notify_one();
  return Submit::Ok;
}

bool Dispatcher::cancel(const std::shared_ptr<Job>& job) {
  bool cancelled = false;
  {
    std::lock_guard lock(mu_);
    if (auto it = std::find(queue_.begin(), queue_.end(), job); it != queue_.end()) queue_.erase(it);
    if (running_ == job) {
      job->request_cancel();
      return true;  // the dispatcher writes the cancelled state when the render stops
    }
    cancelled = job->cancel_queued();
  }
  if (cancelled) {
    persist(*job);
    store_.finished(job);
  }
  return cancelled;
}

bool Dispatcher::reprioritize(const std::shared_ptr<Job>& job, int priority) {
  {
    std::lock_guard lock(mu_);
    auto it = std::find(queue_.begin(), queue_.end(), job);
    if (it == queue_.end() || !job->set_priority(priority)) return false;
    queue_.erase(it);
    enqueue(job);
  }
  try {
    store_.persist_priority(*job);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera serve: job %s: cannot write its priority: %s\n", job->id().c_str(), e.what());
  }
  return true;
}

size_t Dispatcher::queue_length() const {
  std::lock_guard lock(mu_);
  return queue_.size();
}

void Dispatcher::shutdown(ShutdownMode mode) {
  std::vector<std::shared_ptr<Job>> cancelled;
  {
    std::lock_guard lock(mu_);
    if (!stopping_) mode_ = mode;
    stopping_ = true;
    if (mode_ != ShutdownMode::Finish) {
      for (auto it = queue_.begin(); it != queue_.end();) {
        if (mode_ == ShutdownMode::Requeue && (*it)->durable()) {
          ++it;
          continue;
        }
        if ((*it)->cancel_queued()) cancelled.push_back(*it);
        it = queue_.erase(it);
      }
      if (running_) running_->request_cancel();
    }
  }
  for (const auto& j : cancelled) persist(*j);
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void Dispatcher::run() {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock lock(mu_);
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_ && (mode_ != ShutdownMode::Finish || queue_.empty())) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      if (!job->start()) continue;  // cancelled between queue and start
      running_ = job;
    }
    persist(*job);
    run_job(job);
    std::lock_guard lock(mu_);
    running_.reset();
  }
}

void Dispatcher::run_job(const std::shared_ptr<Job>& job) {
  try {
    const RenderRequest& req = job->request(load_);
    RenderCallbacks cb = job->callbacks();
    cb.reference = req.reference.get();
    cb.reference_name = job->config().reference;
    cb.environment = req.environment;
    cb.environment_reused = req.environment_reused;
    const PreparedSceneCache::Lookup prepared = cache_.get(req.scene.scene, job->config().tlas, job->config().accel);
    cb.prepared = prepared.prepared;
    cb.prepared_reused = prepared.hit;
    cb.flip = true;
    RenderedFrame frame = render_(pool_, *job, req, job->config(), cb);
    RenderResult& r = frame.render;
    metrics_.render(r.stats.counters.rays(), r.stats.render_seconds);
    metrics_.rank_tiles(frame.rank_tiles);
    bool give_back = false;
    {
      std::lock_guard lock(mu_);
      give_back = r.stats.cancelled && stopping_ && mode_ == ShutdownMode::Requeue && job->durable();
    }
    if (give_back) {
      job->requeue(false);  // stopped by the shutdown, not by its client: it runs again on the next start
    } else {
      std::optional<StoredImages> stored = store_.save_images(*job, r, frame.extra_stats);
      job->finish(std::move(r), std::move(stored), frame.extra_stats);
    }
  } catch (const ApiError& e) {  // a stored request that no longer loads (a named scene removed)
    job->fail(e.code(), e.what());
  } catch (const InputError& e) {
    job->fail("invalid", e.what());
  } catch (const std::exception& e) {
    bool retry = false;
    {
      std::lock_guard lock(mu_);
      retry = job->attempts() < job->max_attempts() && !(stopping_ && mode_ == ShutdownMode::Cancel);
      if (retry) {
        job->requeue(true);
        enqueue(job);
      }
    }
    if (!retry) job->fail("render_failed", e.what());
  }
  persist(*job);
  if (is_final(job->state())) store_.finished(job);
  try {
    store_.retain();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera serve: cannot forget old jobs: %s\n", e.what());
  }
}

}  // namespace tessera::server
