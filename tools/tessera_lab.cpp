/// `tessera-lab`: the lab commands (converge, scale, bench, stability),
/// usually reached as `tessera COMMAND`. Kept apart so the product
/// executable links neither the benchmarks (and Embree) nor the studies.
#include "tools/cli_common.h"
#include "tools/cli_main.h"

#include <stdexcept>
#include <string>

namespace {

tessera::cli::CommandFn lab_command(std::string_view name) {
  if (name == "converge") return tessera::cli::run_converge;
  if (name == "scale") return tessera::cli::run_scale;
  if (name == "bench") return tessera::cli::run_bench;
  if (name == "stability") return tessera::cli::run_stability;
  return nullptr;
}

int not_here(const tessera::cli::CommandInfo& info, int, char**) {
  throw tessera::cli::UsageError("'" + std::string(info.name) + "' is a command of tessera, not tessera-lab");
}

}  // namespace

int main(int argc, char** argv) { return tessera::cli::run_main(argc, argv, lab_command, not_here); }
