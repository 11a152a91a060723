#include "io/scene_budget.h"

namespace tessera {

void SceneBudget::charge(uint64_t bytes, const std::string& field, const std::string& what) {
  // Declared sizes come from the file and may be absurd: no wrap-around.
  const bool wraps = bytes > UINT64_MAX - used_;
  const uint64_t total = wraps ? UINT64_MAX : used_ + bytes;
  if (total > limit_) {
    const std::string sum = wraps ? "more than " + std::to_string(UINT64_MAX) : std::to_string(total);
    throw OverBudgetError(name_ + ": " + field, (what.empty() ? std::string() : what + ": ") + "needs " +
                                                     std::to_string(bytes) + " bytes, which brings the scene to " + sum +
                                                     " bytes, over the limit of " + std::to_string(limit_) + " bytes");
  }
  used_ = total;
}

}  // namespace tessera
