#pragma once
/// Running Tessera's helper scripts in tools/ (FLIP, plots) with Python.
/// These are optional extras: a missing interpreter or module is reported,
/// never fatal, and nothing the core renders depends on them.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace tessera {

struct ScriptResult {
  bool started = false;  ///< the interpreter could be run at all
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
  [[nodiscard]] bool ok() const { return started && exit_code == 0; }
  /// The last non-empty line of the output (the scripts answer there).
  [[nodiscard]] std::string last_line() const;
};

/// Tessera's data folder beside its executables: <exe>/../share/tessera
/// (the build tree mirrors the install; tools/CMakeLists.txt fills it).
[[nodiscard]] std::filesystem::path data_dir();
/// The interpreter: $TESSERA_PYTHON, else the data folder's venv (in the
/// build tree a link to the repository's .venv), else /usr/bin/python3
/// (Debian's, which has python3-matplotlib), else python3.
[[nodiscard]] std::string python_interpreter();
/// The helper scripts: the data folder's tools/ ($TESSERA_TOOLS_DIR overrides).
[[nodiscard]] std::string tools_dir();

/// Runs `argv` (argv[0] looked up on PATH) with `input` as its standard input
/// (through an unlinked temporary file, so a child that exits early cannot
/// break a pipe) and collects its output. Blocks until it exits.
[[nodiscard]] ScriptResult run_process(std::vector<std::string> argv, std::string_view input = {});

/// Runs `python tools/<script> args...` with `input` as its standard input
/// (through an unlinked temporary file, so a child that exits early cannot
/// break a pipe) and collects its output. Blocks until it exits.
[[nodiscard]] ScriptResult run_tool_script(const std::string& script, const std::vector<std::string>& args,
                                           std::string_view input = {});

}  // namespace tessera
