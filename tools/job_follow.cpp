#include "tools/job_follow.h"

#include <chrono>
#include <thread>

namespace tessera::cli {
namespace {

constexpr auto kPollInterval = std::chrono::milliseconds(200);

bool final_status(const nlohmann::json& st) { return st.is_object() && is_final_state(st.value("state", "")); }

}  // namespace

bool is_final_state(const std::string& state) { return state == "done" || state == "failed" || state == "cancelled"; }

nlohmann::json follow_job(ApiClient& api, const std::string& id, const StatusFn& on_status) {
  const std::string status_path = "/v1/jobs/" + id;
  bool streams = true;
  for (;;) {
    if (streams) {
      nlohmann::json last;
      const ApiClient::StreamEnd end = api.stream(status_path + "/events", [&](const ServerEvent& e) {
        nlohmann::json st = nlohmann::json::parse(e.data, nullptr, false);
        if (!st.is_object() || !st.contains("state")) return true;  // an event of another kind
        on_status(st);
        last = std::move(st);
        return !final_status(last);
      });
      if (final_status(last)) return last;
      if (end == ApiClient::StreamEnd::NoStream) streams = false;
    }
    // Polled, or a stream that ended early: the status decides.
    const nlohmann::json st = api.get(status_path);
    on_status(st);
    if (final_status(st)) return st;
    std::this_thread::sleep_for(kPollInterval);
  }
}

nlohmann::json follow_batch(ApiClient& api, const std::string& id, const StatusFn& on_report) {
  for (;;) {
    const nlohmann::json report = api.get("/v1/batches/" + id);
    on_report(report);
    const std::string state = report.value("state", "");
    if (state != "queued" && state != "running") return report;
    std::this_thread::sleep_for(kPollInterval);
  }
}

}  // namespace tessera::cli
