#pragma once
/// Jobs and batches by id, for GET and DELETE. Ids are random 64-bit hex,
/// so one client cannot guess another's. Finished jobs beyond `jobs_kept`
/// are forgotten oldest first (their images with them); so are batches.
#include "server/job.h"

#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <vector>

namespace tessera::server {

/// A batch names its jobs by id: a job forgotten by the store shows as
/// "expired" in the batch, so memory stays bounded by `jobs_kept`.
struct Batch {
  std::string id;
  std::vector<std::string> job_ids;
  std::vector<nlohmann::ordered_json> labels;  ///< per job: the sweep values (in sweep order) or the entry index
};

class JobStore {
 public:
  explicit JobStore(size_t jobs_kept) : jobs_kept_(jobs_kept) {}

  [[nodiscard]] std::string new_id(char prefix);
  void add(const std::shared_ptr<Job>& job);
  void add(const std::shared_ptr<Batch>& batch, const std::vector<std::shared_ptr<Job>>& jobs);
  [[nodiscard]] std::shared_ptr<Job> job(const std::string& id) const;
  [[nodiscard]] std::shared_ptr<Batch> batch(const std::string& id) const;

 private:
  void evict();  // with mu_ held

  const size_t jobs_kept_;
  mutable std::mutex mu_;
  std::mt19937_64 rng_{std::random_device{}()};
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::deque<std::shared_ptr<Job>> job_order_;
  std::map<std::string, std::shared_ptr<Batch>> batches_;
  std::deque<std::shared_ptr<Batch>> batch_order_;
};

}  // namespace tessera::server
