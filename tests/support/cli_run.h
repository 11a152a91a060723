#pragma once
/// Runs the real `tessera` binary (TESSERA_BINARY) for the end-to-end CLI
/// tests: its exit code and its stdout and stderr together.
#include <sys/wait.h>

#include <cstdio>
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

}  // namespace tessera::test
