#pragma once
/// A process-wide value built on first use, thread-safe (a function-local
/// static), and whether it has been built yet: for tables a render builds
/// before its timed loop and tests check were built there.
#include <atomic>

namespace tessera {

template <class T>
class BuiltOnce {
 public:
  /// The value, made by `make()` the first time any thread asks.
  template <class Make>
  [[nodiscard]] static const T& get(Make&& make) {
    static const T value = [&] {
      T v = make();
      flag().store(true, std::memory_order_release);  // once, not on every lookup
      return v;
    }();
    return value;
  }
  [[nodiscard]] static bool built() { return flag().load(std::memory_order_acquire); }

 private:
  static std::atomic<bool>& flag() {
    static std::atomic<bool> f{false};
    return f;
  }
};

}  // namespace tessera
