/// The `tessera` command line: a thin front end; the logic lives in the libraries.
#include "cli_common.h"
#include "load_error.h"

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

namespace {

constexpr const char* kHelp = R"(usage: tessera COMMAND [options]

Tessera: a multi-threaded path tracer for glTF 2.0 scenes, writing OpenEXR.

commands:
  render    render one scene to an EXR        (tessera render --help)
  serve     the HTTP render service           (tessera serve --help)
  converge  error against time per sampler    (tessera converge --help)
  scale     thread scaling and its projection (tessera scale --help)
  bench     benchmarks: traverse, build, render, tlas-model, sampler (tessera bench --help)
  stability run the numerical-stability cases (tessera stability --help)

options:
  -h, --help  this text
)";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "--help")) {
    std::fputs(kHelp, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string cmd = argv[1];
  try {
    if (cmd == "render") return tessera::cli::run_render(argc - 2, argv + 2);
    if (cmd == "serve") return tessera::cli::run_serve(argc - 2, argv + 2);
    if (cmd == "converge") return tessera::cli::run_converge(argc - 2, argv + 2);
    if (cmd == "scale") return tessera::cli::run_scale(argc - 2, argv + 2);
    if (cmd == "bench") return tessera::cli::run_bench(argc - 2, argv + 2);
    if (cmd == "stability") return tessera::cli::run_stability(argc - 2, argv + 2);
    throw tessera::cli::UsageError("unknown command '" + cmd + "' (see tessera --help)");
  } catch (const tessera::cli::UsageError& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());
    return 2;
  } catch (const tessera::InputError& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera: error: %s\n", e.what());
    return 1;
  }
}
