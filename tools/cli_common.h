#pragma once
/// Pieces shared by the `tessera` subcommands: argument errors, loading a
/// config from --config/--set, and writing a render's outputs.
#include "film.h"
#include "render_config.h"
#include "render_stats.h"

#include <nlohmann/json.hpp>

#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace tessera::cli {

/// A usage error: printed as one line, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Reads --config FILE (a JSON object) and applies each --set key=JSON in order.
[[nodiscard]] RenderConfig load_config(const std::string& config_path, const std::vector<std::string>& sets);

/// The stats JSON plus the effective config, as written by --stats and into EXR headers.
[[nodiscard]] nlohmann::json stats_document(const RenderStats& st, const RenderConfig& cfg);

/// Writes the film to an EXR with the stats and config as header attributes.
void write_film_exr(const std::string& path, const Film& film, const RenderStats& st, const RenderConfig& cfg);

/// A progress bar on stderr, drawn only when stderr is a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled);
  void update(size_t done, size_t total);
  void finish();

 private:
  bool enabled_;
  std::mutex mu_;  ///< render threads report concurrently
  size_t last_percent_ = size_t(-1);
};

int run_render(int argc, char** argv);
int run_stability(int argc, char** argv);

}  // namespace tessera::cli
