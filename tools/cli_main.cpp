#include "tools/cli_main.h"

#include "core/input_error.h"
#include "tools/cli_common.h"

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

namespace tessera::cli {
namespace {

void print_help(std::FILE* out) {
  std::fputs(
      "usage: tessera COMMAND [options]\n\n"
      "Tessera: a multi-threaded path tracer for glTF 2.0 scenes, writing OpenEXR.\n\ncommands:\n",
      out);
  for (const CommandInfo& c : kCommands)
    std::fprintf(out, "  %-9.*s %.*s\n", int(c.name.size()), c.name.data(), int(c.summary.size()), c.summary.data());
  std::fputs("\noptions:\n  -h, --help  this text\n  --version   the version\n", out);
}

}  // namespace

int run_main(int argc, char** argv, const std::function<CommandFn(std::string_view)>& dispatch,
             const std::function<int(const CommandInfo&, int, char**)>& fallback) {
  if (argc < 2 || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "--help")) {
    print_help(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::printf("tessera %s\n", TESSERA_VERSION);
    return 0;
  }
  const std::string cmd = argv[1];
  try {
    const CommandInfo* info = find_command(cmd);
    if (!info) throw UsageError("unknown command '" + cmd + "' (see tessera --help)");
    if (const CommandFn fn = dispatch(cmd)) return fn(argc - 2, argv + 2);
    return fallback(*info, argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());
    return 2;
  } catch (const InputError& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace tessera::cli
