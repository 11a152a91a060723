#pragma once
/// The bytes one scene's conversion may allocate (LoadOptions::max_scene_bytes),
/// charged before each large allocation: accessor arrays as their declared
/// counts say, decoded images as their headers say, instances per node
/// visited. A scene over the limit is refused naming what crossed it, before
/// that is allocated, so a small file cannot make the loader allocate much.
#include "core/input_error.h"

#include <cstdint>
#include <string>

namespace tessera {

/// Valid input whose estimated memory exceeds the limit: refused before it
/// is allocated (the server answers 422 "over_budget").
class OverBudgetError : public InputError {
 public:
  OverBudgetError(std::string field, const std::string& message)
      : InputError(Kind::Invalid, std::move(field), message) {}
};

class SceneBudget {
 public:
  SceneBudget(uint64_t limit, std::string name) : limit_(limit), name_(std::move(name)) {}

  /// Adds `bytes` for `field` ("meshes[0].primitives[1].indices", "images[0]"),
  /// `what` saying what they are ("accessors[3], 67108864 elements");
  /// OverBudgetError naming both, the size, the total and the limit when the
  /// total would exceed the limit.
  void charge(uint64_t bytes, const std::string& field, const std::string& what = {});
  [[nodiscard]] uint64_t used() const { return used_; }
  [[nodiscard]] uint64_t limit() const { return limit_; }

 private:
  uint64_t limit_;
  uint64_t used_ = 0;
  std::string name_;
};

}  // namespace tessera
