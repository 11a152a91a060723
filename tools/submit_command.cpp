/// `tessera submit`: a scene (or a batch file) to a `tessera serve` server;
/// with --wait it follows the job to its end, with -o it downloads the image.
#include "core/input_error.h"
#include "core/input_file.h"
#include "core/strict_json.h"
#include "io/output_files.h"
#include "tools/api_client.h"
#include "tools/cli_args.h"
#include "tools/cli_common.h"
#include "tools/config_flags.h"
#include "tools/job_follow.h"
#include "tools/progress_line.h"
#include "tools/scene_arg.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <optional>

namespace tessera::cli {
namespace {

constexpr const char* kSubmitHelp = R"(usage: tessera submit SCENE|BATCH.json [options]

Sends a render to a `tessera serve` server as a job, or a batch file as a
batch, and prints its id. With --wait it follows the job to its end (a
progress line on stdout); with -o it then downloads the image.

SCENE is a scene name the server knows (a file of its --scenes folder, e.g.
cornell-bunny) or a local .glb or .gltf file, sent inline: a .gltf's buffers
and images are packed in as data: URIs, and must lie inside its folder.
BATCH.json is a batch body, {"jobs": [...]} or {"scene", "config", "sweep"},
posted as it is (server/README.md); --wait then prints the batch summary.

options:
  --server URL          the server (default: $TESSERA_SERVER, else http://127.0.0.1:8080)
                        ($TESSERA_TOKEN: the token a server with --token-file wants)
  --wait                follow the job (or batch) until it ends
  -o, --output FILE     wait, then write the job's image: .exr (linear, the
                        stats in its header) or .png (8-bit sRGB)
  --priority N          queue priority, -100..100 (for servers with priorities)
)";

constexpr const char* kSubmitHelpTail = R"(  -h, --help            this text

Exit codes: 0 submitted (done, with --wait); 1 the job failed or was
cancelled, a server error, or no server at URL; 2 bad arguments, or a
request the server refused as invalid (a 4xx answer).
)";

struct SubmitArgs {
  std::string target, server, output;
  bool wait = false;
  std::optional<int> priority;
  ConfigFlags config;
};

SubmitArgs parse_args(int argc, char** argv, bool& help) {
  SubmitArgs s;
  for (ArgCursor args(argc, argv, "submit"); args.next();) {
    const std::string& a = args.arg();
    if (args.help()) {
      help = true;
      return s;
    } else if (s.config.take(args)) continue;
    else if (a == "--server") s.server = args.value();
    else if (a == "--wait") s.wait = true;
    else if (a == "-o" || a == "--output") s.output = args.value();
    else if (a == "--priority") s.priority = parse_int(args.value(), a, -100, 100);
    else args.positional(s.target, " (one SCENE or BATCH.json per submit)");
  }
  if (s.target.empty()) throw UsageError("missing SCENE or BATCH.json (see tessera submit --help)");
  if (!s.output.empty()) {
    const std::string ext = std::filesystem::path(s.output).extension().string();
    if (ext != ".exr" && ext != ".png") throw UsageError("-o: '" + s.output + "' must end in .exr or .png");
    s.wait = true;
  }
  return s;
}

/// A larger batch would exceed the server's default request body limit.
constexpr uint64_t kMaxBatchBytes = 64ull << 20;

/// Ordered: a sweep's axes vary in the order the file writes them.
nlohmann::ordered_json read_batch(const std::string& path) {
  const std::string text = read_input_file(path, path, "batch file", kMaxBatchBytes);
  nlohmann::ordered_json body;
  const JsonProblem p = parse_strict_json(text, body);
  if (!p.ok()) throw InputError(InputError::Kind::Malformed, path, describe_json_problem(p));
  if (!body.is_object())
    throw InputError(InputError::Kind::Malformed, path,
                     "not a JSON object (a batch is {\"jobs\": [...]} or {\"scene\", \"config\", \"sweep\"})");
  return body;
}

std::string seconds_text(const nlohmann::json& st) {
  const double s = st.value("running_seconds", 0.0);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", s);
  return buf;
}

/// The last lines of a finished job: how it went, or why not.
int report_job(const nlohmann::json& st) {
  const std::string state = st.value("state", "");
  const std::string id = st.value("id", "");
  if (state != "done") {
    const nlohmann::json& err = st.contains("error") ? st["error"] : nlohmann::json(nullptr);
    const std::string why = err.is_object() ? err.value("message", "") : "";
    std::fprintf(stderr, "tessera: job %s %s%s\n", id.c_str(), state.c_str(), why.empty() ? "" : (": " + why).c_str());
    return 1;
  }
  const nlohmann::json& stats = st["stats"];
  std::printf("job %s done: %.3f s render", id.c_str(), stats.value("render_seconds", 0.0));
  if (stats.contains("samples_per_pixel")) std::printf(", %llu spp", stats["samples_per_pixel"].get<unsigned long long>());
  if (stats.contains("est_relmse") && stats["est_relmse"].is_number())
    std::printf(", est relMSE %.4g", stats["est_relmse"].get<double>());
  if (stats.contains("relmse") && stats["relmse"].is_number()) std::printf(", relMSE %.4g", stats["relmse"].get<double>());
  std::printf("\n");
  return 0;
}

void download(ApiClient& api, const std::string& id, const std::string& output) {
  const bool png = std::filesystem::path(output).extension() == ".png";
  const std::string bytes = api.download("/v1/jobs/" + id + (png ? "/image.png" : "/image.exr"));
  StagedOutputs out;
  out.stage_text(output, bytes);
  out.commit();
  std::printf("wrote %s\n", output.c_str());
}

int submit_job(ApiClient& api, const SubmitArgs& s) {
  nlohmann::json body = {{"scene", scene_object(s.target)}};
  if (nlohmann::json config = s.config.given(); !config.empty()) body["config"] = std::move(config);
  if (s.priority) body["priority"] = *s.priority;
  const nlohmann::json links = api.post("/v1/jobs", body.dump());
  const std::string id = links.value("id", "");
  if (id.empty()) throw std::runtime_error("the server at " + api.url().text() + " answered POST /v1/jobs without a job id");
  if (!s.wait) {
    std::printf("%s\n", id.c_str());
    return 0;
  }
  ProgressLine line(stdout, isatty(STDOUT_FILENO));
  const nlohmann::json st = follow_job(api, id, [&](const nlohmann::json& status) {
    line.show(id, status.value("state", "?"), status.value("progress", 0.0), seconds_text(status));
  });
  line.end();
  const int code = report_job(st);
  if (code == 0 && !s.output.empty()) download(api, id, s.output);
  return code;
}

int submit_batch(ApiClient& api, const SubmitArgs& s) {
  if (!s.config.empty()) throw UsageError("--config and --set apply to a SCENE; a batch file carries its own configs");
  if (!s.output.empty()) throw UsageError("-o applies to a SCENE; a batch's images are at /v1/jobs/{id}/image.exr");
  nlohmann::ordered_json body = read_batch(s.target);
  if (s.priority) body["priority"] = *s.priority;
  const nlohmann::json links = api.post("/v1/batches", body.dump());
  const std::string id = links.value("id", "");
  if (id.empty()) throw std::runtime_error("the server at " + api.url().text() + " answered POST /v1/batches without a batch id");
  if (!s.wait) {
    std::printf("%s\n", id.c_str());
    return 0;
  }
  ProgressLine line(stdout, isatty(STDOUT_FILENO));
  const nlohmann::json report = follow_batch(api, id, [&](const nlohmann::json& r) {
    const nlohmann::json& jobs = r.contains("jobs") && r["jobs"].is_array() ? r["jobs"] : nlohmann::json::array();
    double progress = 0.0;
    size_t finished = 0;
    for (const nlohmann::json& j : jobs) {
      progress += j.value("progress", 0.0);
      finished += is_final_state(j.value("state", ""));
    }
    const std::string detail = std::to_string(finished) + "/" + std::to_string(jobs.size()) + " jobs finished";
    line.show(id, r.value("state", "?"), jobs.empty() ? 0.0 : progress / double(jobs.size()), detail);
  });
  line.end();
  if (report.contains("summary") && report["summary"].is_object() && report["summary"].contains("table"))
    std::printf("%s", report["summary"]["table"].get<std::string>().c_str());
  return report.value("state", "") == "done" ? 0 : 1;
}

}  // namespace

int run_submit(int argc, char** argv) {
  bool help = false;
  const SubmitArgs s = parse_args(argc, argv, help);
  if (help) {
    std::fputs(kSubmitHelp, stdout);
    std::fputs(kConfigFlagsHelp, stdout);
    std::fputs(kSubmitHelpTail, stdout);
    return 0;
  }
  ApiClient api(choose_server(s.server));
  if (is_batch_file(s.target)) return submit_batch(api, s);
  if (!s.output.empty()) check_output_path(s.output, "-o");  // before the render, not after
  return submit_job(api, s);
}

}  // namespace tessera::cli
