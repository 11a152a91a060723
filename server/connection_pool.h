#pragma once
/// The threads that serve connections, one per open connection: made as
/// connections arrive (a few kept from the start), up to a maximum, and kept
/// once made. cpp-httplib's fixed ThreadPool lets a few slow connections
/// take every thread, leaving newcomers queued behind them.
#include <httplib.h>

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tessera::server {

class ConnectionPool final : public httplib::TaskQueue {
 public:
  /// `warm` threads from the start, at most `max` in all.
  ConnectionPool(size_t warm, size_t max);
  ~ConnectionPool() override;

  /// Runs `fn` on an idle thread, a new one if none is idle and there is
  /// room, else as soon as a thread is free.
  void enqueue(std::function<void()> fn) override;
  /// Runs what is queued, then joins every thread.
  void shutdown() override;

 private:
  void work();

  const size_t max_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> tasks_;
  std::vector<std::thread> threads_;
  size_t idle_ = 0;
  bool stopping_ = false;
};

}  // namespace tessera::server
