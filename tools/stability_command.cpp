/// `tessera stability`: runs the stability cases and prints their table.
#include "tools/cli_args.h"
#include "tools/cli_common.h"
#include "lab/stability_cases.h"

#include <chrono>
#include <cstdio>
#include <string>

namespace tessera::cli {
namespace {

constexpr const char* kStabilityHelp = R"(usage: tessera stability [--slow] [--scenes DIR]

Runs the numerical-stability cases (closed and open meshes at extreme scales,
cornell-bunny far from the origin and at extreme scales, axis-parallel rays,
degenerate input, extreme cameras, stiff furnaces, a tiny bright light, limits
of depth, spp, sample index and dimension, image size and threads) and prints
a markdown table: case, check, figure, result. Progress goes to stderr.
Exit code 1 when a case fails.

options:
  --slow        also the slow cases: Russian roulette at max_depth 1000 with
                albedo up to 0.999, and an 8192x8192 render (about 4 GB)
  --scenes DIR  folder holding cornell-bunny.gltf (default: scenes)
  -h, --help    this text
)";

}  // namespace

int run_stability(int argc, char** argv) {
  std::string scenes = "scenes";
  bool slow = false;
  for (ArgCursor args(argc, argv, "stability"); args.next();) {
    const std::string& a = args.arg();
    if (args.help()) {
      std::fputs(kStabilityHelp, stdout);
      return 0;
    } else if (a == "--slow") slow = true;
    else if (a == "--scenes") scenes = args.value();
    else args.unknown();
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<stability::Row> rows = stability::run_all(scenes, slow);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fputs(stability::markdown(rows).c_str(), stdout);
  size_t failed = 0;
  for (const auto& r : rows) failed += !r.pass;
  std::printf("\n%zu cases, %zu failed, %.1f s\n", rows.size(), failed, s);
  return failed ? 1 : 0;
}

}  // namespace tessera::cli
