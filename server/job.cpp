#include "server/job.h"

#include "io/exr_io.h"
#include "scheduler/stats_document.h"
#include "server/job_database.h"
#include "server/metrics.h"
#include "server/preview_png.h"

#include <algorithm>

namespace tessera::server {
namespace {

double seconds_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

nlohmann::json optional_number(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

}  // namespace

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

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

std::optional<JobState> parse_state(const std::string& name) {
  for (int i = 0; i < kJobStates; ++i)
    if (name == state_name(JobState(i))) return JobState(i);
  return std::nullopt;
}

Job::Job(JobMeta meta, RenderRequest request, Metrics* metrics, const DataDir* data_dir)
    : meta_(std::move(meta)),
      scene_label_(request.scene.label),
      config_(request.config),
      metrics_(metrics),
      data_dir_(data_dir),
      request_(std::move(request)),
      load_seconds_(request_->scene.load_seconds),
      created_(std::chrono::steady_clock::now()) {}

Job::Job(JobMeta meta, const CheckedRequest& request, Metrics* metrics, const DataDir* data_dir)
    : meta_(std::move(meta)),
      scene_label_(request.scene_label),
      config_(request.config),
      metrics_(metrics),
      data_dir_(data_dir),
      scene_spec_(request.scene_spec),
      config_json_(Json::parse(request.config.to_json().dump())),
      created_(std::chrono::steady_clock::now()) {}

Job::Job(const JobRow& row, RenderConfig config, Metrics* metrics, const DataDir* data_dir)
    : meta_{row.id, row.batch, row.seq, row.priority, row.max_attempts, row.attempts, row.created_at, true},
      scene_label_(row.scene_label),
      config_(std::move(config)),
      metrics_(metrics),
      data_dir_(data_dir),
      live_times_(false) {
  const std::optional<JobState> s = parse_state(row.state);
  state_ = s && is_final(*s) ? *s : JobState::Queued;
  started_at_ = row.started_at;
  finished_at_ = row.finished_at;
  error_code_ = row.error_code;
  error_ = row.error_message;
  if (!row.stats.empty()) {
    stats_doc_ = nlohmann::json::parse(row.stats, nullptr, false);
    if (stats_doc_.is_discarded()) stats_doc_ = nullptr;
    else render_seconds_ = stats_doc_.value("render_seconds", 0.0);
  }
  if (state_ == JobState::Done) {
    stored_ = {row.image, row.preview, row.image_bytes};
    image_bytes_ = row.image_bytes;
    progress_ = 1.0;
  }
  if (!is_final(state_)) {
    scene_spec_ = std::make_shared<const Json>(Json::parse(row.scene));
    config_json_ = Json::parse(row.config);
    started_at_.reset();
  }
}

void Job::changed() {
  ++changes_;
  cv_.notify_all();
}

void Job::set_state(JobState to) {
  if (metrics_) metrics_->job_state(state_, to);
  if (state_ == JobState::Running && to != JobState::Running) {
    std::lock_guard p(preview_mu_);
    preview_ = {};  // a live preview is of a running attempt only
  }
  state_ = to;
  if (is_final(to)) {
    finished_ = std::chrono::steady_clock::now();
    finished_at_ = unix_now();
    request_.reset();  // the scene and its maps are no longer needed
    scene_spec_.reset();
    config_json_ = nullptr;
  }
  changed();
}

JobState Job::state() const {
  std::lock_guard lock(mu_);
  return state_;
}

double Job::load_seconds() const {
  std::lock_guard lock(mu_);
  return load_seconds_;
}

int Job::attempts() const {
  std::lock_guard lock(mu_);
  return meta_.attempts;
}

int Job::priority() const {
  std::lock_guard lock(mu_);
  return meta_.priority;
}

bool Job::set_priority(int priority) {
  std::lock_guard lock(mu_);
  if (state_ != JobState::Queued) return false;
  meta_.priority = priority;
  changed();
  return true;
}

double Job::progress() const {
  std::lock_guard lock(mu_);
  if (state_ == JobState::Done) return 1.0;
  if (state_ == JobState::Queued) return 0.0;
  return progress_.load(std::memory_order_relaxed);
}

uint64_t Job::changes() const {
  std::lock_guard lock(mu_);
  return changes_;
}

uint64_t Job::passes_done() const {
  std::lock_guard lock(mu_);
  return passes_;
}

bool Job::start() {
  std::lock_guard lock(mu_);
  if (state_ != JobState::Queued) return false;
  ++meta_.attempts;
  started_ = std::chrono::steady_clock::now();
  started_at_ = unix_now();
  progress_ = 0.0;
  passes_ = 0;
  {
    std::lock_guard p(preview_mu_);
    preview_ = RgbImage{config_.width, config_.height,
                        std::vector<float>(size_t(config_.width) * size_t(config_.height) * 3, 0.0f)};
  }
  set_state(JobState::Running);
  return true;
}

const RenderRequest& Job::request(const RequestLoader& load) {
  std::unique_lock lock(mu_);
  if (!request_) {
    const Json body = {{"scene", *scene_spec_}, {"config", config_json_}};
    lock.unlock();  // loading may take a while; readers must not wait on it
    RenderRequest r = load(body);
    lock.lock();
    load_seconds_ = r.scene.load_seconds;
    request_ = std::move(r);
  }
  return *request_;
}

void Job::on_work_done(double fraction) {
  // Tiles finish out of order across threads: keep the largest fraction seen.
  double cur = progress_.load(std::memory_order_relaxed);
  while (cur < fraction && !progress_.compare_exchange_weak(cur, fraction, std::memory_order_relaxed)) {
  }
  std::lock_guard lock(mu_);
  changed();
}

void Job::on_tile(const Tile& t, const Film& film) {
  std::lock_guard lock(preview_mu_);
  if (preview_.width != film.width() || preview_.height != film.height()) return;
  for (int y = t.y0; y < t.y1; ++y)
    for (int x = t.x0; x < t.x1; ++x) {
      const FilmPixel& p = film.at(x, y);
      float* out = &preview_.rgb[(size_t(y) * size_t(preview_.width) + size_t(x)) * 3];
      for (int c = 0; c < 3; ++c) out[c] = float(p.mean(c));
    }
}

Json Job::request_body() const {
  std::lock_guard lock(mu_);
  const Json scene = scene_spec_ ? *scene_spec_ : request_ ? request_->scene_spec : Json();
  return {{"scene", scene}, {"config", Json::parse(config_.to_json().dump())}};
}

RenderCallbacks Job::callbacks() {
  RenderCallbacks cb;
  cb.cancel = &cancel_;
  cb.work_done = [this](double f) { on_work_done(f); };
  cb.tile_done = [this](const Tile& t, const Film& film) { on_tile(t, film); };
  cb.pass_done = [this](const PassRecord&) {
    std::lock_guard lock(mu_);
    ++passes_;
    changed();
  };
  return cb;
}

void Job::finish(RenderResult&& r, std::optional<StoredImages> stored, const nlohmann::json& extra_stats) {
  r.stats.load_seconds = load_seconds_;
  std::lock_guard lock(mu_);
  stats_doc_ = stats_document(r.stats, config_, extra_stats);
  render_seconds_ = r.stats.render_seconds;
  if (!r.stats.cancelled) {
    if (stored) {
      stored_ = std::move(*stored);
      image_bytes_ = stored_.bytes;
    } else {
      exr_options_ = film_exr_options(r.stats, config_, extra_stats);
      image_ = r.film.image();
      channels_ = r.film.extra_channels();
      image_bytes_ = int64_t(image_.rgb.size() * sizeof(float));
      for (const ChannelPlane& c : channels_) image_bytes_ += int64_t(c.values.size() * sizeof(float));
    }
    progress_ = 1.0;
  }
  set_state(r.stats.cancelled ? JobState::Cancelled : JobState::Done);
}

void Job::fail(const std::string& code, const std::string& message) {
  std::lock_guard lock(mu_);
  error_code_ = code;
  error_ = message;
  set_state(JobState::Failed);
}

void Job::requeue(bool count_attempt) {
  std::lock_guard lock(mu_);
  if (state_ != JobState::Running) return;
  if (!count_attempt) --meta_.attempts;
  started_at_.reset();
  progress_ = 0.0;
  set_state(JobState::Queued);
}

bool Job::cancel_queued() {
  std::lock_guard lock(mu_);
  if (state_ != JobState::Queued) return false;
  cancel_.cancel();
  set_state(JobState::Cancelled);
  return true;
}

JobState Job::wait(std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mu_);
  cv_.wait_for(lock, timeout, [&] { return is_final(state_); });
  return state_;
}

uint64_t Job::wait_change(uint64_t seen, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mu_);
  cv_.wait_for(lock, timeout, [&] { return changes_ != seen; });
  return changes_;
}

nlohmann::json Job::stats() const {
  std::lock_guard lock(mu_);
  return stats_doc_;
}

double Job::render_seconds() const {
  std::lock_guard lock(mu_);
  return render_seconds_;
}

int64_t Job::image_bytes() const {
  std::lock_guard lock(mu_);
  return image_bytes_;
}

StoredImages Job::stored_images() const {
  std::lock_guard lock(mu_);
  return stored_;
}

nlohmann::json Job::status_json() const {
  const double prog = progress();
  std::lock_guard lock(mu_);
  nlohmann::json j = {{"id", meta_.id},
                      {"state", state_name(state_)},
                      {"progress", prog},
                      {"scene", scene_label_},
                      {"width", config_.width},
                      {"height", config_.height},
                      {"spp", config_.samples_per_pixel()},
                      {"priority", meta_.priority},
                      {"attempts", meta_.attempts},
                      {"max_attempts", meta_.max_attempts},
                      {"durable", meta_.durable},
                      {"created_at", meta_.created_at},
                      {"started_at", optional_number(started_at_)},
                      {"finished_at", optional_number(finished_at_)}};
  j["batch"] = meta_.batch.empty() ? nlohmann::json(nullptr) : nlohmann::json(meta_.batch);
  const bool started = started_at_.has_value();
  if (live_times_) {
    const auto now = std::chrono::steady_clock::now();
    j["queued_seconds"] = seconds_between(created_, started ? started_ : (is_final(state_) ? finished_ : now));
    j["running_seconds"] = started ? seconds_between(started_, is_final(state_) ? finished_ : now) : 0.0;
  } else {  // read back from the database: from its timestamps, which a clock jump may have put out of order
    const double now = unix_now();
    const double start = started_at_.value_or(finished_at_.value_or(now));
    j["queued_seconds"] = std::max(0.0, start - meta_.created_at);
    j["running_seconds"] = started ? std::max(0.0, finished_at_.value_or(now) - *started_at_) : 0.0;
  }
  j["passes"] = passes_;
  j["stats"] = stats_doc_;
  if (!error_.empty()) j["error"] = {{"code", error_code_}, {"message", error_}, {"field", nullptr}};
  else j["error"] = nullptr;
  return j;
}

JobUpdate Job::update_row() const {
  const double prog = progress();
  std::lock_guard lock(mu_);
  JobUpdate u;
  u.state = state_name(state_);
  u.progress = prog;
  u.attempts = meta_.attempts;
  u.started_at = started_at_;
  u.finished_at = finished_at_;
  if (!stats_doc_.is_null()) u.stats = stats_doc_.dump();
  u.error_code = error_code_;
  u.error_message = error_;
  u.image = stored_.exr;
  u.preview = stored_.png;
  u.image_bytes = stored_.bytes;
  return u;
}

Bytes Job::exr() {
  std::lock_guard enc(encode_mu_);
  if (exr_) return exr_;
  StoredImages stored;
  {
    std::lock_guard lock(mu_);
    if (state_ != JobState::Done) return nullptr;
    stored = stored_;
  }
  if (!stored.exr.empty()) return std::make_shared<const std::vector<uint8_t>>(data_dir_->read_image(stored.exr));
  exr_ = std::make_shared<const std::vector<uint8_t>>(encode_exr(image_, exr_options_, channels_));
  return exr_;
}

Bytes Job::preview_png() {
  std::lock_guard enc(encode_mu_);
  if (png_) return png_;
  StoredImages stored;
  RgbImage snapshot;
  bool running = false;
  {
    std::lock_guard lock(mu_);
    if (state_ == JobState::Running) {
      running = true;
      std::lock_guard p(preview_mu_);
      snapshot = preview_;
    } else if (state_ != JobState::Done) {
      return nullptr;
    }
    stored = stored_;
  }
  if (running)  // encoded outside the locks: tiles keep arriving meanwhile
    return snapshot.width > 0 ? std::make_shared<const std::vector<uint8_t>>(encode_preview_png(snapshot)) : nullptr;
  if (!stored.png.empty()) return std::make_shared<const std::vector<uint8_t>>(data_dir_->read_image(stored.png));
  png_ = std::make_shared<const std::vector<uint8_t>>(encode_preview_png(image_));
  return png_;
}

}  // namespace tessera::server
