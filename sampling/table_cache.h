#pragma once
/// A tiny process-wide cache of per-seed sampler tables, so that building a
/// sampler per tile does not rebuild its tables. Tables are immutable once
/// built (or build lazily in a thread-safe, order-independent way), so
/// sharing one can never change a value.
#include <algorithm>
#include <cstdint>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace tessera {

/// Keeps the tables of the few most recently requested keys alive (a render
/// uses one seed; tests cycle through several). Building under the lock is
/// deliberate: concurrent first requests for a key wait for one build.
/// Table must be constructible from the key.
template <typename Table>
std::shared_ptr<const Table> cached_table(uint64_t key) {
  constexpr size_t kCapacity = 4;
  static std::mutex mutex;
  static std::vector<std::pair<uint64_t, std::shared_ptr<const Table>>> recent;  // most recent first
  std::lock_guard lock(mutex);
  auto it = std::find_if(recent.begin(), recent.end(), [key](const auto& e) { return e.first == key; });
  if (it == recent.end()) {
    if (recent.size() == kCapacity) recent.pop_back();
    recent.emplace(recent.begin(), key, std::make_shared<const Table>(key));
  } else {
    std::rotate(recent.begin(), it, it + 1);
  }
  return recent.front().second;
}

}  // namespace tessera
