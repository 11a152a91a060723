#include "server/dispatcher.h"

#include "server/metrics.h"

#include <algorithm>

namespace tessera::server {

Dispatcher::Dispatcher(Metrics& metrics, size_t max_queue, size_t scene_cache_bytes)
    : metrics_(metrics), max_queue_(max_queue), cache_(scene_cache_bytes), thread_([this] { run(); }) {}

Dispatcher::~Dispatcher() { shutdown(ShutdownMode::Cancel); }

Dispatcher::Submit Dispatcher::submit(const std::vector<std::shared_ptr<Job>>& jobs) {
  {
    std::lock_guard lock(mu_);
    if (stopping_) return Submit::ShuttingDown;
    if (queue_.size() + jobs.size() > max_queue_) return Submit::QueueFull;
    queue_.insert(queue_.end(), jobs.begin(), jobs.end());
    // Counted here, under the lock, so the dispatcher cannot move a job on first.
    for (size_t i = 0; i < jobs.size(); ++i) metrics_.job_state(std::nullopt, JobState::Queued);
  }
  cv_.notify_one();
  return Submit::Ok;
}

bool Dispatcher::cancel(const std::shared_ptr<Job>& job) {
  std::lock_guard lock(mu_);
  if (auto it = std::find(queue_.begin(), queue_.end(), job); it != queue_.end()) {
    queue_.erase(it);
    return job->cancel_queued();
  }
  if (running_ == job) {
    job->request_cancel();
    return true;
  }
  return false;
}

size_t Dispatcher::queue_length() const {
  std::lock_guard lock(mu_);
  return queue_.size();
}

void Dispatcher::shutdown(ShutdownMode mode) {
  {
    std::lock_guard lock(mu_);
    stopping_ = true;
    if (mode == ShutdownMode::Cancel) {
      for (const auto& j : queue_) j->cancel_queued();
      queue_.clear();
      if (running_) running_->request_cancel();
    }
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void Dispatcher::run() {
  for (;;) {
    std::shared_ptr<Job> job;
    std::shared_ptr<const Scene> scene;
    {
      std::unique_lock lock(mu_);
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, and nothing left to finish
      job = std::move(queue_.front());
      queue_.pop_front();
      scene = job->start();
      if (!scene) continue;  // cancelled between queue and start
      running_ = job;
    }
    try {
      RenderCallbacks cb;
      cb.progress = [&job](size_t done, size_t total) { job->on_progress(done, total); };
      cb.cancel = &job->cancel_token();
      cb.reference = job->reference();
      cb.reference_name = job->config().reference;
      cb.environment_map = job->environment_map();
      const PreparedSceneCache::Lookup prepared = cache_.get(scene, job->config().tlas, job->config().accel);
      cb.prepared = prepared.prepared;
      cb.prepared_reused = prepared.hit;
      cb.flip = true;
      RenderResult r = render_scene(pool_, *scene, job->config(), cb);
      metrics_.render(r.stats.counters.rays(), r.stats.render_seconds);
      scene.reset();
      job->finish(std::move(r));
    } catch (const std::exception& e) {
      job->fail(e.what());
    }
    std::lock_guard lock(mu_);
    running_.reset();
  }
}

}  // namespace tessera::server
