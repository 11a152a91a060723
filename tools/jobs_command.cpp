/// `tessera jobs`: a server's jobs, newest first, as a table.
#include "server/text_table.h"
#include "tools/api_client.h"
#include "tools/cli_args.h"
#include "tools/cli_common.h"

#include <cmath>
#include <cstdio>
#include <ctime>

namespace tessera::cli {
namespace {

constexpr const char* kJobsHelp = R"(usage: tessera jobs [options]

Lists the jobs of a `tessera serve` server, newest first: id, state,
progress, scene, image size, priority and when it was created (local time).

options:
  --server URL          the server (default: $TESSERA_SERVER, else http://127.0.0.1:8080)
                        ($TESSERA_TOKEN: the token a server with --token-file wants)
  --state S             only jobs in state S: queued, running, done, failed or cancelled
  --batch ID            only the jobs of batch ID
  --limit N             at most N jobs, 1..1000 (default 100)
  -h, --help            this text

Exit codes: 0 listed; 1 a server error or no server at URL; 2 bad arguments
or a request the server refused (a 4xx answer).
)";

constexpr const char* kNone = "–";

const char* kStates[] = {"queued", "running", "done", "failed", "cancelled"};

std::string check_state(const std::string& s) {
  for (const char* k : kStates)
    if (s == k) return s;
  throw UsageError("--state expects queued, running, done, failed or cancelled, got '" + s + "'");
}

/// A status field, or the same key of the job's effective config (servers
/// whose status does not carry it yet).
nlohmann::json field(const nlohmann::json& st, const char* key) {
  if (st.contains(key) && !st[key].is_null()) return st[key];
  if (st.contains("stats") && st["stats"].is_object() && st["stats"].contains("config")) {
    const nlohmann::json& c = st["stats"]["config"];
    if (c.contains(key)) return c[key];
  }
  return nullptr;
}

std::string size_cell(const nlohmann::json& st) {
  const nlohmann::json w = field(st, "width"), h = field(st, "height");
  return w.is_number() && h.is_number() ? std::to_string(w.get<long long>()) + "×" + std::to_string(h.get<long long>()) : kNone;
}

std::string time_cell(const nlohmann::json& st) {
  if (!st.contains("created_at") || !st["created_at"].is_number()) return kNone;
  const std::time_t t = std::time_t(std::floor(st["created_at"].get<double>()));
  std::tm local{};
  char buf[32];
  if (!localtime_r(&t, &local) || !std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &local)) return kNone;
  return buf;
}

std::string text_cell(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  return v.is_null() ? kNone : v.dump();
}

std::vector<std::string> row(const nlohmann::json& st) {
  const double p = st.value("progress", 0.0);
  return {text_cell(field(st, "id")),  text_cell(field(st, "state")),
          std::to_string(int(std::floor(p * 100.0))) + "%",
          text_cell(field(st, "scene")), size_cell(st), text_cell(field(st, "priority")), time_cell(st)};
}

}  // namespace

int run_jobs(int argc, char** argv) {
  std::string server, state, batch;
  int limit = 100;
  for (ArgCursor args(argc, argv, "jobs"); args.next();) {
    const std::string& a = args.arg();
    if (args.help()) {
      std::fputs(kJobsHelp, stdout);
      return 0;
    } else if (a == "--server") server = args.value();
    else if (a == "--state") state = check_state(args.value());
    else if (a == "--batch") batch = args.value();
    else if (a == "--limit") limit = parse_int(args.value(), a, 1, 1000);
    else args.unknown();
  }
  ApiClient api(choose_server(server));
  std::string query = "/v1/jobs?limit=" + std::to_string(limit);
  if (!state.empty()) query += "&state=" + state;
  if (!batch.empty()) query += "&batch=" + httplib::detail::encode_query_param(batch);
  const nlohmann::json answer = api.get(query);
  if (!answer.contains("jobs") || !answer["jobs"].is_array())
    throw std::runtime_error("the server at " + api.url().text() + " answered GET /v1/jobs without a job list");
  std::vector<std::vector<std::string>> table = {{"id", "state", "progress", "scene", "size", "priority", "created"}};
  for (const nlohmann::json& st : answer["jobs"]) table.push_back(row(st));
  std::fputs(server::text_table(table).c_str(), stdout);
  if (answer["jobs"].empty()) std::printf("(no jobs)\n");
  if (answer.contains("next") && answer["next"].is_string())
    std::printf("(more than %d: raise --limit to see older ones)\n", limit);
  return 0;
}

}  // namespace tessera::cli
