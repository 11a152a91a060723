#include "server/job_store.h"

#include "io/exr_io.h"
#include "scheduler/stats_document.h"
#include "server/metrics.h"
#include "server/preview_png.h"
#include "server/render_request.h"

#include <sys/random.h>

#include <cerrno>
#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace tessera::server {

JobStore::JobStore(RetentionLimits limits, std::unique_ptr<DataDir> data_dir)
    : limits_(limits), data_dir_(std::move(data_dir)) {
  if (data_dir_) {
    db_ = std::make_unique<JobDatabase>(data_dir_->database_path());
    seq_ = db_->max_seq();
  }
}

std::string JobStore::new_id(char prefix) {
  for (;;) {
    unsigned char r[16];
    for (size_t got = 0; got < sizeof r;) {
      const ssize_t n = ::getrandom(r + got, sizeof r - got, 0);
      if (n < 0 && errno != EINTR) throw std::runtime_error("getrandom failed");
      if (n > 0) got += size_t(n);
    }
    std::string id(1, prefix);
    char hex[3];
    for (unsigned char b : r) {
      std::snprintf(hex, sizeof hex, "%02x", b);
      id += hex;
    }
    std::lock_guard lock(mu_);
    if (!jobs_.count(id) && !batches_.count(id)) return id;
  }
}

int64_t JobStore::next_seq() {
  std::lock_guard lock(mu_);
  return ++seq_;
}

void JobStore::index(const std::shared_ptr<Job>& job) {
  jobs_[job->id()] = job;
  by_seq_[job->seq()] = job;
}

void JobStore::add(const std::vector<std::shared_ptr<Job>>& jobs, const std::vector<Json>& requests,
                   const std::shared_ptr<Batch>& batch) {
  if (db_) {
    std::vector<JobRow> rows;
    for (size_t i = 0; i < jobs.size(); ++i) {
      const Job& j = *jobs[i];
      if (!j.durable()) continue;
      JobRow r;
      r.id = j.id();
      r.seq = j.seq();
      r.batch = j.batch_id();
      r.priority = j.priority();
      r.max_attempts = j.max_attempts();
      r.state = state_name(JobState::Queued);
      const Json& req = requests.at(i);
      r.scene = req.at("scene").dump();
      r.config = req.contains("config") ? req.at("config").dump() : "{}";
      r.scene_label = j.scene_label();
      r.created_at = j.created_at();
      rows.push_back(std::move(r));
    }
    BatchRow b;
    if (batch) {
      // Labels keep their key order (the sweep's): they are read back in it.
      const nlohmann::json ids = batch->job_ids;
      const nlohmann::ordered_json labels = batch->labels;
      b = {batch->id, batch->seq, batch->created_at, ids.dump(), labels.dump()};
    }
    if (!rows.empty()) db_->insert(rows, batch ? &b : nullptr);
  }
  std::lock_guard lock(mu_);
  for (const auto& j : jobs) index(j);
  if (batch) batches_[batch->id] = batch;
}

void JobStore::remove(const std::vector<std::shared_ptr<Job>>& jobs) {
  std::vector<std::string> ids;
  {
    std::lock_guard lock(mu_);
    for (const auto& j : jobs) {
      jobs_.erase(j->id());
      by_seq_.erase(j->seq());
      if (!j->batch_id().empty()) batches_.erase(j->batch_id());
      if (j->durable()) ids.push_back(j->id());
    }
  }
  if (db_) db_->erase(ids);
}

std::shared_ptr<Job> JobStore::job(const std::string& id) const {
  std::lock_guard lock(mu_);
  auto it = jobs_.find(id);
  return it == jobs_.end() ? nullptr : it->second;
}

std::shared_ptr<Batch> JobStore::batch(const std::string& id) const {
  std::lock_guard lock(mu_);
  auto it = batches_.find(id);
  return it == batches_.end() ? nullptr : it->second;
}

std::vector<std::shared_ptr<Job>> JobStore::list(const JobFilter& f, bool* more) const {
  std::vector<std::shared_ptr<Job>> out;
  if (more) *more = false;
  std::lock_guard lock(mu_);
  auto it = f.before ? by_seq_.lower_bound(*f.before) : by_seq_.end();
  while (it != by_seq_.begin()) {
    --it;
    const Job& j = *it->second;
    if (!f.batch.empty() && j.batch_id() != f.batch) continue;
    if (f.state && j.state() != *f.state) continue;
    if (out.size() == f.limit) {
      if (more) *more = true;
      break;
    }
    out.push_back(it->second);
  }
  return out;
}

std::optional<StoredImages> JobStore::save_images(const Job& job, const RenderResult& r,
                                                  const nlohmann::json& extra_stats) const {
  if (!db_ || !job.durable() || r.stats.cancelled) return std::nullopt;
  RenderStats st = r.stats;
  st.load_seconds = job.load_seconds();
  const RgbImage image = r.film.image();
  const std::vector<uint8_t> exr = encode_exr(image, film_exr_options(st, job.config(), extra_stats), r.film.extra_channels());
  const std::vector<uint8_t> png = encode_preview_png(image);
  StoredImages s;
  s.exr = data_dir_->write_image(job.id() + ".exr", exr);
  try {
    s.png = data_dir_->write_image(job.id() + ".png", png);
  } catch (...) {
    data_dir_->remove_image(s.exr);
    throw;
  }
  s.bytes = int64_t(exr.size() + png.size());
  return s;
}

void JobStore::persist(const Job& job) {
  if (db_ && job.durable()) db_->update(job.id(), job.update_row());
}

void JobStore::persist_priority(const Job& job) {
  if (db_ && job.durable()) db_->set_priority(job.id(), job.priority());
}

void JobStore::finished(const std::shared_ptr<Job>& job) {
  std::lock_guard lock(mu_);
  finished_.push_back(job);
  finished_bytes_ += uint64_t(job->image_bytes());
}

void JobStore::retain() {
  std::vector<std::shared_ptr<Job>> gone;
  {
    std::lock_guard lock(mu_);
    while (!finished_.empty() && (finished_.size() > limits_.keep_jobs || finished_bytes_ > limits_.keep_bytes)) {
      std::shared_ptr<Job> j = std::move(finished_.front());
      finished_.pop_front();
      finished_bytes_ -= uint64_t(j->image_bytes());
      if (jobs_.erase(j->id()) == 0) continue;  // taken back by remove()
      by_seq_.erase(j->seq());
      gone.push_back(std::move(j));
    }
    // A batch goes with the last of its jobs.
    for (const auto& j : gone) {
      auto b = batches_.find(j->batch_id());
      if (b == batches_.end()) continue;
      bool any = false;
      for (const std::string& id : b->second->job_ids) any = any || jobs_.count(id);
      if (!any) batches_.erase(b);
    }
  }
  if (gone.empty()) return;
  std::vector<std::string> ids;
  for (const auto& j : gone) {
    if (!j->durable()) continue;
    ids.push_back(j->id());
    const StoredImages s = j->stored_images();
    if (!s.exr.empty()) data_dir_->remove_image(s.exr);
    if (!s.png.empty()) data_dir_->remove_image(s.png);
  }
  if (db_) db_->erase(ids);
}

std::vector<std::shared_ptr<Job>> JobStore::recover(Metrics* metrics) {
  std::vector<std::shared_ptr<Job>> unfinished;
  if (!db_) return unfinished;
  std::vector<std::shared_ptr<Job>> failed;
  for (const JobRow& row : db_->jobs()) {
    RenderConfig cfg;
    std::string bad_config;
    try {
      cfg = parse_config(Json::parse(row.config));
    } catch (const std::exception& e) {
      bad_config = e.what();
    }
    std::shared_ptr<Job> job;
    try {
      job = std::make_shared<Job>(row, cfg, metrics, data_dir_.get());
    } catch (const std::exception& e) {
      throw StoreError(data_dir_->database_path() + ": job " + row.id + ": its stored request is not valid JSON (" +
                       e.what() + ")");
    }
    if (metrics) metrics->job_state(std::nullopt, job->state());
    if (!is_final(job->state())) {
      if (!bad_config.empty()) {
        job->fail("invalid", "the stored config no longer parses: " + bad_config);
        failed.push_back(job);
      } else if (row.state == state_name(JobState::Running) && row.attempts >= row.max_attempts) {
        job->fail("interrupted", "the server stopped during each of its " + std::to_string(row.attempts) +
                                     " attempts (max_attempts " + std::to_string(row.max_attempts) + ")");
        failed.push_back(job);
      } else {
        unfinished.push_back(job);
      }
    }
    std::lock_guard lock(mu_);
    index(job);
    seq_ = std::max(seq_, row.seq);
    if (is_final(job->state())) {
      finished_.push_back(job);
      finished_bytes_ += uint64_t(job->image_bytes());
    }
  }
  for (const BatchRow& row : db_->batches()) {
    auto b = std::make_shared<Batch>();
    b->id = row.id;
    b->seq = row.seq;
    b->created_at = row.created_at;
    try {
      b->job_ids = nlohmann::json::parse(row.job_ids).get<std::vector<std::string>>();
      for (const auto& l : nlohmann::ordered_json::parse(row.labels)) b->labels.push_back(l);
    } catch (const std::exception& e) {
      throw StoreError(data_dir_->database_path() + ": batch " + row.id + ": its job list is not valid JSON (" +
                       e.what() + ")");
    }
    std::lock_guard lock(mu_);
    batches_[b->id] = b;
  }
  for (const auto& j : failed) persist(*j);
  // Rows written as running go back to queued, as the jobs now are.
  for (const auto& j : unfinished) persist(*j);
  return unfinished;
}

}  // namespace tessera::server
