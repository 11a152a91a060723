#pragma once
/// The summary of a batch: one row per job naming its scene, size, spp and
/// thread count, its render seconds, speed-up and efficiency, and its error
/// (`est_relmse`, the render's own estimate; `relmse`, against the config's
/// reference). Speed-ups compare like with like: only jobs of the same scene
/// whose configs differ in `threads` alone form a group, and each is
/// measured against the group's finished job with the fewest threads. A job
/// in no group (or whose group has no finished job yet) has null speed-up and
/// efficiency, "–" in the table.
#include "render/render_config.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace tessera::server {

/// What the summary reads of one job of a batch.
struct SummaryJob {
  std::string id;
  nlohmann::ordered_json label;        ///< the sweep values, or {"entry": i} in a listed batch
  nlohmann::json status;               ///< the job's status; {"state": "expired"} once forgotten
  std::optional<RenderConfig> config;  ///< empty once forgotten
};

/// {"baseline", "rows", "table"}: the rows as JSON, and the same as a text
/// table with padded columns for people reading the answer.
[[nodiscard]] nlohmann::json batch_summary(const std::vector<SummaryJob>& jobs);

}  // namespace tessera::server
