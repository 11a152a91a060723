#include "server/connection_pool.h"

#include <algorithm>

namespace tessera::server {

ConnectionPool::ConnectionPool(size_t warm, size_t max) : max_(std::max<size_t>(1, max)) {
  std::lock_guard lock(mu_);
  for (size_t i = 0; i < std::min(warm, max_); ++i) threads_.emplace_back([this] { work(); });
}

ConnectionPool::~ConnectionPool() { shutdown(); }

void ConnectionPool::enqueue(std::function<void()> fn) {
  std::unique_lock lock(mu_);
  if (stopping_) {  // no thread would take it: run it here (it closes its socket)
    lock.unlock();
    fn();
    return;
  }
  tasks_.push_back(std::move(fn));
  // A task already waiting counts against the idle threads that will take it.
  if (idle_ < tasks_.size() && threads_.size() < max_) threads_.emplace_back([this] { work(); });
  cv_.notify_one();
}

void ConnectionPool::shutdown() {
  std::vector<std::thread> threads;
  {
    std::lock_guard lock(mu_);
    stopping_ = true;
    threads.swap(threads_);
  }
  cv_.notify_all();
  for (std::thread& t : threads) t.join();
}

void ConnectionPool::work() {
  std::unique_lock lock(mu_);
  for (;;) {
    ++idle_;
    cv_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
    --idle_;
    if (tasks_.empty()) return;  // stopping, nothing left
    std::function<void()> fn = std::move(tasks_.front());
    tasks_.pop_front();
    lock.unlock();
    fn();
    lock.lock();
  }
}

}  // namespace tessera::server
