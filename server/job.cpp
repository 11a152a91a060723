#include "server/job.h"

#include "server/metrics.h"
#include "server/preview_png.h"
#include "scheduler/stats_document.h"
#include "io/exr_io.h"

namespace tessera::server {
namespace {

double seconds_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

const char* state_name(JobState s) {
  switch (s) {
    case JobState::Queued: return "queued";
    case JobState::Running: return "running";
    case JobState::Done: return "done";
    case JobState::Failed: return "failed";
    case JobState::Cancelled: return "cancelled";
  }
  return "?";
}

Job::Job(std::string id, RenderRequest request, Metrics* metrics, std::string batch_id)
    : id_(std::move(id)),
      batch_id_(std::move(batch_id)),
      scene_label_(request.scene.label),
      config_(request.config),
      load_seconds_(request.scene.load_seconds),
      reference_(std::move(request.reference)),
      environment_map_(std::move(request.environment_map)),
      metrics_(metrics),
      scene_(std::move(request.scene.scene)),
      created_(std::chrono::steady_clock::now()) {}

void Job::set_state(JobState to) {
  if (metrics_) metrics_->job_state(state_, to);
  state_ = to;
  if (is_final(to)) finished_ = std::chrono::steady_clock::now();
  cv_.notify_all();
}

JobState Job::state() const {
  std::lock_guard lock(mu_);
  return state_;
}

double Job::progress() const {
  std::lock_guard lock(mu_);
  if (state_ == JobState::Done) return 1.0;
  const size_t total = tiles_total_.load(std::memory_order_relaxed);
  return total ? double(tiles_done_.load(std::memory_order_relaxed)) / double(total) : 0.0;
}

std::shared_ptr<const Scene> Job::start() {
  std::lock_guard lock(mu_);
  if (state_ != JobState::Queued) return nullptr;
  started_ = std::chrono::steady_clock::now();
  set_state(JobState::Running);
  return std::move(scene_);
}

void Job::on_progress(size_t done, size_t total) {
  tiles_total_.store(total, std::memory_order_relaxed);
  // Tiles finish out of order across threads: keep the largest count seen.
  size_t cur = tiles_done_.load(std::memory_order_relaxed);
  while (cur < done && !tiles_done_.compare_exchange_weak(cur, done, std::memory_order_relaxed)) {
  }
}

void Job::finish(RenderResult&& r) {
  r.stats.load_seconds = load_seconds_;
  std::lock_guard lock(mu_);
  stats_ = std::move(r.stats);
  has_stats_ = true;
  if (!stats_.cancelled) {
    image_ = r.film.image();
    channels_ = r.film.extra_channels();
  }
  set_state(stats_.cancelled ? JobState::Cancelled : JobState::Done);
}

void Job::fail(const std::string& message) {
  std::lock_guard lock(mu_);
  error_ = message;
  set_state(JobState::Failed);
}

bool Job::cancel_queued() {
  std::lock_guard lock(mu_);
  if (state_ != JobState::Queued) return false;
  cancel_.cancel();
  scene_.reset();
  set_state(JobState::Cancelled);
  return true;
}

JobState Job::wait(std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mu_);
  cv_.wait_for(lock, timeout, [&] { return is_final(state_); });
  return state_;
}

nlohmann::json Job::stats() const {
  std::lock_guard lock(mu_);
  return has_stats_ ? stats_document(stats_, config_) : nlohmann::json(nullptr);
}

double Job::render_seconds() const {
  std::lock_guard lock(mu_);
  return has_stats_ ? stats_.render_seconds : 0.0;
}

nlohmann::json Job::status_json() const {
  const double prog = progress();
  std::lock_guard lock(mu_);
  const auto now = std::chrono::steady_clock::now();
  nlohmann::json j = {{"id", id_}, {"state", state_name(state_)}, {"progress", prog}, {"scene", scene_label_}};
  j["batch"] = batch_id_.empty() ? nlohmann::json(nullptr) : nlohmann::json(batch_id_);
  const bool started = state_ != JobState::Queued && started_.time_since_epoch().count() != 0;
  j["queued_seconds"] = seconds_between(created_, started ? started_ : (is_final(state_) ? finished_ : now));
  j["running_seconds"] = started ? seconds_between(started_, is_final(state_) ? finished_ : now) : 0.0;
  j["stats"] = has_stats_ ? stats_document(stats_, config_) : nlohmann::json(nullptr);
  if (!error_.empty()) j["error"] = {{"code", "render_failed"}, {"message", error_}, {"field", nullptr}};
  else j["error"] = nullptr;
  return j;
}

Bytes Job::exr() {
  std::lock_guard enc(encode_mu_);
  if (exr_) return exr_;
  ExrOptions opt;
  {
    std::lock_guard lock(mu_);
    if (state_ != JobState::Done) return nullptr;
    opt = film_exr_options(stats_, config_);
  }
  exr_ = std::make_shared<const std::vector<uint8_t>>(encode_exr(image_, opt, channels_));
  return exr_;
}

Bytes Job::preview_png() {
  std::lock_guard enc(encode_mu_);
  if (png_) return png_;
  {
    std::lock_guard lock(mu_);
    if (state_ != JobState::Done) return nullptr;
  }
  png_ = std::make_shared<const std::vector<uint8_t>>(encode_preview_png(image_));
  return png_;
}

}  // namespace tessera::server
