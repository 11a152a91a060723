#pragma once
/// Runs the real `tessera` binary (TESSERA_BINARY) for the end-to-end CLI
/// tests: its exit code and its stdout and stderr together.
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace tessera::test {

struct CliRun {
  int code;         ///< exit status, -1 when it did not exit normally
  std::string out;  ///< stdout and stderr together
};

inline CliRun run_tessera(const std::string& args) {
  const std::string cmd = std::string(TESSERA_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  CliRun r{-1, {}};
  if (!p) return r;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// `s` as one shell word.
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// A run with stdout and stderr apart, and how long it took.
struct CliOutcome {
  int code = -1;  ///< exit status; 128 + the signal when it was killed
  std::string out, err;
  double seconds = 0.0;
};

/// Runs TESSERA_BINARY with `args` (shell-quoted where needed) after
/// `prefix` (a wrapper command), stdin empty; its output goes through files
/// in `log_dir`.
inline CliOutcome run_tessera_logged(const std::filesystem::path& log_dir, const std::string& args,
                                     const std::string& prefix = "") {
  const std::filesystem::path out = log_dir / "stdout.txt", err = log_dir / "stderr.txt";
  const std::string cmd = prefix + shell_quote(TESSERA_BINARY) + " " + args + " >" + shell_quote(out.string()) +
                          " 2>" + shell_quote(err.string()) + " </dev/null";
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  CliOutcome r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace tessera::test
