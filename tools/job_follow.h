#pragma once
/// Waiting for a job or a batch to finish, telling each status seen. A job
/// is followed through its event stream (GET /v1/jobs/{id}/events) when the
/// server has one, else by polling its status; a stream that stalls or
/// breaks is picked up again from the status, so a long queue wait is no
/// error. Batches are polled (GET /v1/batches/{id}).
#include "tools/api_client.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>

namespace tessera::cli {

using StatusFn = std::function<void(const nlohmann::json& status)>;

/// The job's final status (done, failed or cancelled).
[[nodiscard]] nlohmann::json follow_job(ApiClient& api, const std::string& id, const StatusFn& on_status);

/// The batch's report once no job of it is queued or running.
[[nodiscard]] nlohmann::json follow_batch(ApiClient& api, const std::string& id, const StatusFn& on_report);

[[nodiscard]] bool is_final_state(const std::string& state);

}  // namespace tessera::cli
