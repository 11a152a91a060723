#include "tools/cli_common.h"

#include "core/input_error.h"
#include "core/input_file.h"
#include "core/strict_json.h"
#include "io/output_files.h"
#include "scheduler/script_runner.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <mutex>
#include <optional>

namespace tessera::cli {

nlohmann::json read_config_file(const std::string& path) {
  const std::string text = read_input_file(path, path, "config file", kMaxTextInputBytes);
  nlohmann::json j;
  const JsonProblem p = parse_strict_json(text, j);
  if (!p.ok()) throw InputError(InputError::Kind::Malformed, path, describe_json_problem(p));
  return j;
}

std::pair<std::string, nlohmann::json> parse_set(const std::string& s) {
  const auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0) throw UsageError("--set expects key=JSON, got '" + s + "'");
  const std::string text = s.substr(eq + 1);
  const std::string key = s.substr(0, eq);
  nlohmann::json v;
  const JsonProblem p = parse_strict_json(text, v);
  if (p.kind == JsonProblem::Kind::Malformed) v = text;  // a bare word such as halton-none is taken as a string
  else if (!p.ok()) throw UsageError("--set " + key + ": " + describe_json_problem(p));
  return {key, v};
}

RenderConfig load_config(const std::string& config_path, const std::vector<std::string>& sets) {
  return load_config(RenderConfig(), config_path, sets);
}

RenderConfig load_config(RenderConfig cfg, const std::string& config_path, const std::vector<std::string>& sets) {
  if (!config_path.empty()) cfg = RenderConfig::from_json(read_config_file(config_path));
  for (const std::string& s : sets) {
    const auto [key, value] = parse_set(s);
    cfg.set(key, value);
  }
  return cfg;
}

std::vector<std::string> split_list(const std::string& text, const std::string& option) {
  std::vector<std::string> out;
  size_t start = 0;
  for (;;) {
    const size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) throw UsageError(option + " expects a comma-separated list, got '" + text + "'");
    out.push_back(item);
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

std::vector<int> parse_int_list(const std::string& text, const std::string& option, int lo, int hi) {
  std::vector<int> out;
  for (const std::string& item : split_list(text, option)) {
    size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || v < lo || v > hi)
      throw UsageError(option + ": '" + item + "' is not an integer in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "]");
    out.push_back(v);
  }
  return out;
}

int parse_int(const std::string& text, const std::string& option, int lo, int hi) {
  const std::vector<int> v = parse_int_list(text, option, lo, hi);
  if (v.size() != 1) throw UsageError(option + " expects one integer, got '" + text + "'");
  return v[0];
}

namespace {

std::optional<double> to_finite(const std::string& text) {
  size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

double parse_number(const std::string& text, const std::string& option) {
  const auto v = to_finite(text);
  if (!v) throw UsageError(option + " expects a number, got '" + text + "'");
  return *v;
}

double parse_positive(const std::string& text, const std::string& option) {
  const auto v = to_finite(text);
  if (!v || !(*v > 0.0)) throw UsageError(option + " expects a number > 0, got '" + text + "'");
  return *v;
}

void check_optional_output(const std::string& path, const std::string& option) {
  if (!path.empty()) check_output_path(path, option);
}

void draw_plot(const std::string& script, const std::string& csv, const std::string& png,
               const std::vector<std::string>& extra_args) {
  std::vector<std::string> args = {"-", png};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  const ScriptResult r = run_tool_script(script, args, csv);
  if (r.ok()) {
    std::printf("wrote %s\n", png.c_str());
  } else if (!r.started) {
    std::printf("note: no plot (%s could not be run); the CSV is complete without it\n", python_interpreter().c_str());
  } else if (r.exit_code == 3) {
    std::printf("note: no plot: %s; the CSV is complete without it\n", r.last_line().c_str());
  } else {
    std::printf("note: plotting failed (tools/%s exit %d): %s\n", script.c_str(), r.exit_code, r.last_line().c_str());
  }
}

ProgressBar::ProgressBar(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {}

void ProgressBar::update(size_t done, size_t total) {
  if (!enabled_ || total == 0) return;
  std::lock_guard lock(mu_);
  const size_t pct = done * 100 / total;
  if (pct == last_percent_) return;
  last_percent_ = pct;
  const int width = 40;
  const int fill = int(pct * width / 100);
  std::fprintf(stderr, "\r[%.*s%*s] %3zu%% (%zu/%zu tiles)", fill, "########################################",
               width - fill, "", pct, done, total);
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (enabled_) std::fprintf(stderr, "\n");
}

void refuse_ranks_without_mpi(const std::string& command) {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    const char* v = std::getenv(var);
    if (v && std::atoi(v) > 1)
      throw UsageError(command + ": started as one of " + v + " MPI ranks (" + var + "=" + v +
                       ") without --mpi, so every rank would " +
                       (command == "serve" ? "serve and render alone" : "render the whole frame alone") +
                       ": add --mpi");
  }
}

}  // namespace tessera::cli
