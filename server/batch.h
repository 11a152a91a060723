#pragma once
/// Batches: many jobs in one request, either listed {"jobs": [{scene,
/// config}, ...]} or as a sweep {"scene", "config", "sweep": {"threads": [1,
/// 2, 4], "sampler": [...]}} — the cartesian product of the swept config
/// keys, in the order written, the last key varying fastest. The summary
/// (batch_summary.h) compares only jobs of one scene whose configs differ in
/// `threads` alone, and gives each job's error beside its time.
#include "server/job_store.h"
#include "server/render_request.h"

#include <vector>

namespace tessera::server {

struct BatchEntry {
  CheckedRequest request;
  Json label;  ///< {"threads": 2, ...} for a sweep, {"entry": i} for a list
};

/// Checks the whole batch (every entry, the limits, the scenes' cost, at most
/// `opt.max_queue` jobs) before anything is queued, loading nothing but
/// image environments' lights into `prepared` (check_render_request);
/// ApiError naming the field otherwise.
[[nodiscard]] std::vector<BatchEntry> parse_batch(const Json& body, SceneLibrary& scenes, PreparedSceneCache& prepared,
                                                 const ServerOptions& opt);

/// GET /v1/batches/{id}: the batch's state, each job's status, the summary table.
[[nodiscard]] nlohmann::json batch_report(const Batch& batch, const JobStore& store);

}  // namespace tessera::server
