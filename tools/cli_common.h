#pragma once
/// Pieces shared by the `tessera` subcommands: argument errors, loading a
/// config from --config/--set, number and list options, a progress bar.
#include "render/render_config.h"
#include "scheduler/render_stats.h"

#include <nlohmann/json.hpp>

#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tessera::cli {

/// A usage error: printed as one line, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Reads --config FILE (a JSON object) and applies each --set key=JSON in order.
[[nodiscard]] RenderConfig load_config(const std::string& config_path, const std::vector<std::string>& sets);
/// The same over `base` instead of the defaults (a --config file replaces it).
[[nodiscard]] RenderConfig load_config(RenderConfig base, const std::string& config_path,
                                       const std::vector<std::string>& sets);
/// The JSON of a --config file, unchecked; InputError naming the file.
[[nodiscard]] nlohmann::json read_config_file(const std::string& path);
/// One --set key=JSON; a value that is not JSON is taken as a string.
[[nodiscard]] std::pair<std::string, nlohmann::json> parse_set(const std::string& text);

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

/// "a,b,c" → {"a", "b", "c"}; empty items are a UsageError naming `option`.
[[nodiscard]] std::vector<std::string> split_list(const std::string& text, const std::string& option);
/// A comma list of integers in [lo, hi].
[[nodiscard]] std::vector<int> parse_int_list(const std::string& text, const std::string& option, int lo, int hi);
/// One integer in [lo, hi].
[[nodiscard]] int parse_int(const std::string& text, const std::string& option, int lo, int hi);
/// A finite number for `option`.
[[nodiscard]] double parse_number(const std::string& text, const std::string& option);
/// A number > 0 for `option`.
[[nodiscard]] double parse_positive(const std::string& text, const std::string& option);
/// An optional output ("" = none) checked before any work, as
/// check_output_path does: exit code 2 naming `option` when it cannot be written.
void check_optional_output(const std::string& path, const std::string& option);
/// Runs tools/<script> - PNG [extra_args] with `csv` on its standard input; prints what
/// happened (a missing matplotlib is a note, not an error).
void draw_plot(const std::string& script, const std::string& csv, const std::string& png,
               const std::vector<std::string>& extra_args = {});

/// UsageError when this process is one of several MPI ranks (mpirun sets
/// OMPI_COMM_WORLD_SIZE, MPICH's launchers and Slurm's srun PMI_SIZE) and
/// `command` runs without --mpi: every rank would do the whole work alone.
void refuse_ranks_without_mpi(const std::string& command);

int run_render(int argc, char** argv);
int run_serve(int argc, char** argv);
int run_submit(int argc, char** argv);
int run_jobs(int argc, char** argv);
int run_converge(int argc, char** argv);
int run_scale(int argc, char** argv);
int run_stability(int argc, char** argv);
/// `tessera bench KIND`: the one dispatcher of every benchmark (bench_command.cpp).
int run_bench(int argc, char** argv);

}  // namespace tessera::cli
