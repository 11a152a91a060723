#include "server/job_store.h"

#include <cstdio>

namespace tessera::server {

std::string JobStore::new_id(char prefix) {
  std::lock_guard lock(mu_);
  for (;;) {
    char buf[24];
    std::snprintf(buf, sizeof buf, "%c%016llx", prefix, static_cast<unsigned long long>(rng_()));
    std::string id(buf);
    if (!jobs_.count(id) && !batches_.count(id)) return id;
  }
}

void JobStore::add(const std::shared_ptr<Job>& job) {
  std::lock_guard lock(mu_);
  jobs_[job->id()] = job;
  job_order_.push_back(job);
  evict();
}

void JobStore::add(const std::shared_ptr<Batch>& batch, const std::vector<std::shared_ptr<Job>>& jobs) {
  std::lock_guard lock(mu_);
  batches_[batch->id] = batch;
  batch_order_.push_back(batch);
  for (const auto& j : jobs) {
    jobs_[j->id()] = j;
    job_order_.push_back(j);
  }
  evict();
}

void JobStore::evict() {
  size_t finished = 0;
  for (const auto& j : job_order_) finished += is_final(j->state());
  for (auto it = job_order_.begin(); finished > jobs_kept_ && it != job_order_.end();) {
    if (is_final((*it)->state())) {
      jobs_.erase((*it)->id());
      it = job_order_.erase(it);
      --finished;
    } else {
      ++it;
    }
  }
  while (batch_order_.size() > jobs_kept_) {
    batches_.erase(batch_order_.front()->id);
    batch_order_.pop_front();
  }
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

}  // namespace tessera::server
