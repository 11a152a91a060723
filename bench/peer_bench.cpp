// Tessera beside a peer renderer (Mitsuba 3) on the profiling setup
// (cornell-bunny 500², 3×3 spp, depth 10), in one run:
//  1. render time, 1 thread: Mitsuba's `mitsuba_render.py` (render only, its
//     own timer) and Tessera's render_seconds, interleaved round by round,
//     ratio of medians (the project's target: Mitsuba / Tessera >= 10);
//  2. time to equal error: Mitsuba's relMSE at the profiling setup's 9 spp
//     against the reference, and the render time Tessera needs for the same
//     relMSE (a ladder of spp, interpolated in log relMSE against log
//     seconds), so a better sampler counts too.
// Mitsuba is optional and bench-only (`pip install mitsuba`); point --python
// at an interpreter that has it.
#include "render/error_metrics.h"
#include "io/exr_io.h"
#include "io/gltf_loader.h"
#include "scheduler/render_scene.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

using namespace tessera;
namespace fs = std::filesystem;

constexpr const char* kHelp = R"(usage: tessera_peer_bench [options]

Times Mitsuba 3 and Tessera on the profiling setup (500x500, 9 spp, depth 10,
1 thread) in one run, and the render time each needs for equal error.

options:
  --python PY          interpreter with the mitsuba module (default $TESSERA_MITSUBA_PYTHON, else python3)
  --mitsuba-script F   default ../shared/tools/mitsuba_render.py beside the source tree
  --mitsuba-scene DIR  default scenes/refs/mitsuba-cornell-bunny
  --scene F            default scenes/cornell-bunny.gltf
  --reference F        default scenes/refs/cornell-bunny-500-d10.exr
  --rounds N           interleaved rounds for the time ratio (default 3)
  --json               one JSON document on stdout instead of the table
)";

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct PeerRun {
  double seconds = 0.0;
  double relmse = 0.0;
};

/// One Mitsuba render of the profiling setup; its own timer covers the render only.
PeerRun run_mitsuba(const std::string& python, const std::string& script, const std::string& scene_dir,
                    const RgbImage& reference, int spp) {
  const fs::path out = fs::temp_directory_path() / ("tessera_peer_" + std::to_string(getpid()) + ".exr");
  const std::string cmd = quote(python) + " " + quote(script) + " " + quote(scene_dir) + " " + quote(out.string()) +
                          " --size " + std::to_string(reference.width) + " --spp " + std::to_string(spp) +
                          " --depth 10 --threads 1 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run " + python);
  std::string output, last;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), int(buf.size()), pipe)) {
    output += buf.data();
    std::string line(buf.data());
    if (line.find_first_not_of(" \r\n") != std::string::npos) last = line;
  }
  const int status = pclose(pipe);
  if (status != 0) throw std::runtime_error("mitsuba failed (" + cmd + "):\n" + output);
  const nlohmann::json j = nlohmann::json::parse(last);
  PeerRun r;
  r.seconds = j.at("seconds").get<double>();
  r.relmse = reference_error(read_image(out.string()), reference).relmse;
  fs::remove(out);
  return r;
}

PeerRun run_tessera(ArenaPool& pool, const Scene& scene, RenderConfig cfg, const RgbImage& reference) {
  cfg.threads = 1;
  RenderCallbacks cb;
  cb.reference = &reference;
  const RenderResult r = render_scene(pool, scene, cfg, cb);
  return {r.stats.render_seconds, r.stats.relmse.value_or(0.0)};
}

struct Rung {
  int spp = 0;
  PeerRun run;
};

/// Seconds at which the ladder's log-log line reaches `target` relMSE
/// (interpolated between the rungs that bracket it; beyond the ladder,
/// extrapolated from its last two rungs).
double seconds_for(const std::vector<Rung>& ladder, double target) {
  size_t i = 1;
  while (i + 1 < ladder.size() && ladder[i].run.relmse > target) ++i;
  const PeerRun& a = ladder[i - 1].run;
  const PeerRun& b = ladder[i].run;
  const double slope = (std::log(b.relmse) - std::log(a.relmse)) / (std::log(b.seconds) - std::log(a.seconds));
  return std::exp(std::log(a.seconds) + (std::log(target) - std::log(a.relmse)) / slope);
}

int run(int argc, char** argv) {
  const std::string src = TESSERA_SOURCE_DIR;
  const char* env_py = std::getenv("TESSERA_MITSUBA_PYTHON");
  std::string python = env_py && *env_py ? env_py : "python3";
  std::string script = src + "/../shared/tools/mitsuba_render.py";
  std::string mitsuba_scene = src + "/scenes/refs/mitsuba-cornell-bunny";
  std::string scene_path = src + "/scenes/cornell-bunny.gltf";
  std::string reference_path = src + "/scenes/refs/cornell-bunny-500-d10.exr";
  int rounds = 3;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kHelp, stdout);
      return 0;
    } else if (a == "--python") python = value();
    else if (a == "--mitsuba-script") script = value();
    else if (a == "--mitsuba-scene") mitsuba_scene = value();
    else if (a == "--scene") scene_path = value();
    else if (a == "--reference") reference_path = value();
    else if (a == "--rounds") rounds = std::max(1, std::atoi(value().c_str()));
    else if (a == "--json") json = true;
    else throw std::invalid_argument("unknown option " + a);
  }

  const RgbImage reference = read_image(reference_path);
  const Scene scene = load_gltf_file(scene_path);
  RenderConfig setup;  // the defaults are the profiling setup
  setup.width = reference.width;
  setup.height = reference.height;
  const int setup_spp = setup.samples_per_pixel();
  ArenaPool pool;

  std::vector<double> mitsuba_s, tessera_s, mitsuba_err, tessera_err;
  for (int r = 0; r < rounds; ++r) {
    const PeerRun m = run_mitsuba(python, script, mitsuba_scene, reference, setup_spp);
    const PeerRun t = run_tessera(pool, scene, setup, reference);
    mitsuba_s.push_back(m.seconds);
    mitsuba_err.push_back(m.relmse);
    tessera_s.push_back(t.seconds);
    tessera_err.push_back(t.relmse);
    std::fprintf(stderr, "round %d: mitsuba %.3f s, tessera %.3f s\n", r + 1, m.seconds, t.seconds);
  }
  const double mitsuba_relmse = median(mitsuba_err);

  // Tessera's error ladder (square strata, like the profiling setup's 3x3).
  std::vector<Rung> ladder;
  for (int k : {1, 2, 3, 4, 6, 8}) {
    RenderConfig c = setup;
    c.spp = {k, k};
    ladder.push_back({k * k, run_tessera(pool, scene, c, reference)});
    std::fprintf(stderr, "ladder %d spp: %.3f s, relMSE %.5f\n", k * k, ladder.back().run.seconds,
                 ladder.back().run.relmse);
    if (ladder.size() >= 2 && ladder.back().run.relmse < mitsuba_relmse) break;
  }
  const double equal_error_s = seconds_for(ladder, mitsuba_relmse);

  const double ms = median(mitsuba_s), ts = median(tessera_s);
  nlohmann::json out = {
      {"setup", {{"width", setup.width}, {"height", setup.height}, {"spp", setup_spp}, {"max_depth", setup.max_depth},
                 {"threads", 1}, {"sampler", std::string(sampler_type_name(setup.sampler))}, {"rounds", rounds}}},
      {"mitsuba", {{"median_render_seconds", ms}, {"relmse", mitsuba_relmse}, {"render_seconds", mitsuba_s}}},
      {"tessera", {{"median_render_seconds", ts}, {"relmse", median(tessera_err)}, {"render_seconds", tessera_s}}},
      {"ratio_mitsuba_over_tessera", ms / ts},
      {"tessera_seconds_to_mitsuba_error", equal_error_s},
      {"equal_error_ratio", ms / equal_error_s},
  };
  nlohmann::json lj = nlohmann::json::array();
  for (const Rung& r : ladder) lj.push_back({{"spp", r.spp}, {"seconds", r.run.seconds}, {"relmse", r.run.relmse}});
  out["tessera_ladder"] = lj;
  if (json) {
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf("profiling setup (%dx%d, %d spp, depth %d, 1 thread), %d interleaved rounds, medians\n", setup.width,
              setup.height, setup_spp, setup.max_depth, rounds);
  std::printf("  mitsuba 3  %8.3f s  relMSE %.5f\n", ms, mitsuba_relmse);
  std::printf("  tessera    %8.3f s  relMSE %.5f  (%s)\n", ts, median(tessera_err),
              std::string(sampler_type_name(setup.sampler)).c_str());
  std::printf("  render time ratio mitsuba / tessera: %.2f\n", ms / ts);
  std::printf("  tessera reaches mitsuba's relMSE in %.3f s: time-to-equal-error ratio %.2f\n", equal_error_s,
              ms / equal_error_s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera_peer_bench: %s\n", e.what());
    return 2;
  }
}
