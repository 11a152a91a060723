#pragma once
/// Every job and batch the server knows, by id and in acceptance order, for
/// GET, listing and DELETE; with a data directory also their durable copy
/// (JobDatabase rows, image files), so accepted jobs outlive the process.
/// Ids are 128 random bits from the OS's CSPRNG, so one client cannot guess
/// another's. Finished jobs beyond --keep-jobs, or whose images pass
/// --keep-bytes, are forgotten oldest first (in the order they finished),
/// rows and files with them; an unfinished job never is.
#include "server/data_dir.h"
#include "server/job.h"
#include "server/job_database.h"

#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace tessera::server {

/// A batch names its jobs by id: a job forgotten by the store shows as
/// "expired" in the batch, so memory stays bounded by the retention limits.
struct Batch {
  std::string id;
  std::vector<std::string> job_ids;
  std::vector<nlohmann::ordered_json> labels;  ///< per job: the sweep values (in sweep order) or the entry index
  int64_t seq = 0;
  double created_at = 0.0;
};

struct RetentionLimits {
  size_t keep_jobs = 256;        ///< finished jobs kept
  uint64_t keep_bytes = 8ull << 30;  ///< bytes of finished images kept
};

/// GET /v1/jobs: newest first, at most `limit`, with seq below `before` (the cursor).
struct JobFilter {
  std::optional<JobState> state;
  std::string batch;
  size_t limit = 100;
  std::optional<int64_t> before;
};

class JobStore {
 public:
  /// In memory only when `data_dir` is null; otherwise opens (or creates)
  /// its job database: StoreError when it cannot.
  JobStore(RetentionLimits limits, std::unique_ptr<DataDir> data_dir);

  [[nodiscard]] bool durable() const { return db_ != nullptr; }
  [[nodiscard]] const DataDir* data_dir() const { return data_dir_.get(); }

  /// A fresh id: prefix + 32 hex digits.
  [[nodiscard]] std::string new_id(char prefix);
  /// The next acceptance number (FIFO order, the listing's cursor).
  [[nodiscard]] int64_t next_seq();

  /// Adds jobs (and their batch). The durable ones are committed to the
  /// database before this returns, with `requests[i]`, the i-th job's
  /// {"scene", "config"} as sent.
  void add(const std::vector<std::shared_ptr<Job>>& jobs, const std::vector<Json>& requests,
           const std::shared_ptr<Batch>& batch = nullptr);
  /// Takes back jobs add() took that the queue then refused.
  void remove(const std::vector<std::shared_ptr<Job>>& jobs);

  [[nodiscard]] std::shared_ptr<Job> job(const std::string& id) const;
  [[nodiscard]] std::shared_ptr<Batch> batch(const std::string& id) const;
  /// The jobs matching `f`, newest first; `more` set when there were more.
  [[nodiscard]] std::vector<std::shared_ptr<Job>> list(const JobFilter& f, bool* more = nullptr) const;

  // --- the dispatcher's side -------------------------------------------
  /// Writes a finished render's EXR and PNG into the data directory for a
  /// durable job; nullopt for an in-memory one. StoreError on a failed write.
  [[nodiscard]] std::optional<StoredImages> save_images(const Job& job, const RenderResult& r,
                                                        const nlohmann::json& extra_stats = nullptr) const;
  /// Writes the job's state to its row (durable jobs only).
  void persist(const Job& job);
  void persist_priority(const Job& job);
  /// The job reached a final state: it joins the finished, in the order
  /// they finished, which retain() forgets from the oldest.
  void finished(const std::shared_ptr<Job>& job);
  /// Forgets finished jobs past the retention limits, oldest first.
  void retain();

  /// The jobs of the database, indexed; returns the unfinished ones in
  /// acceptance order, queued again (a running one counts its attempt; one
  /// past its max_attempts fails instead: the server stopped during each).
  [[nodiscard]] std::vector<std::shared_ptr<Job>> recover(Metrics* metrics);

 private:
  void index(const std::shared_ptr<Job>& job);  // with mu_ held

  const RetentionLimits limits_;
  std::unique_ptr<DataDir> data_dir_;
  std::unique_ptr<JobDatabase> db_;
  mutable std::mutex mu_;
  int64_t seq_ = 0;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::map<int64_t, std::shared_ptr<Job>> by_seq_;
  std::map<std::string, std::shared_ptr<Batch>> batches_;
  std::deque<std::shared_ptr<Job>> finished_;  ///< in finishing order; retain() pops the front
  uint64_t finished_bytes_ = 0;
};

}  // namespace tessera::server
