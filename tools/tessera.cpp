/// `tessera`: the product's command line (render, serve, and the client
/// commands submit and jobs). The lab commands
/// (tools/commands.h) run in `tessera-lab`, found beside this executable.
#include "tools/cli_common.h"
#include "tools/cli_main.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace {

tessera::cli::CommandFn product_command(std::string_view name) {
  if (name == "render") return tessera::cli::run_render;
  if (name == "serve") return tessera::cli::run_serve;
  if (name == "submit") return tessera::cli::run_submit;
  if (name == "jobs") return tessera::cli::run_jobs;
  return nullptr;
}

/// Replaces this process by tessera-lab with the same arguments.
int exec_lab(const tessera::cli::CommandInfo& info, int, char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path lab = self.parent_path() / tessera::cli::kLabExecutable;
  if (ec || !std::filesystem::exists(lab, ec))
    throw std::runtime_error("'" + std::string(info.name) + "' runs in " + std::string(tessera::cli::kLabExecutable) +
                             ", which is not installed beside " + self.string() +
                             " (build it: cmake --build build --target tessera-lab)");
  ::execv(lab.c_str(), argv);
  throw std::runtime_error("cannot run " + lab.string() + ": " + std::strerror(errno));
}

}  // namespace

int main(int argc, char** argv) { return tessera::cli::run_main(argc, argv, product_command, exec_lab); }
