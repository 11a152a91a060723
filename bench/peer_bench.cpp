// Tessera beside a peer renderer (Mitsuba 3) on the profiling setup
// (cornell-bunny 500², 3×3 spp, depth 10), in one run:
//  1. render time, 1 thread: Mitsuba's `mitsuba_render.py` (render only, its
//     own timer) and Tessera's render_seconds, interleaved round by round,
//     ratio of medians (the project's target: Mitsuba / Tessera >= 10);
//  2. time to equal error: Mitsuba's relMSE at the profiling setup's 9 spp
//     against the reference (its render time is its time to that error), and
//     the render time Tessera needs for the same relMSE with each of
//     `tessera converge`'s default samplers (a ladder of spp, read off by
//     time_to_error, the rule converge uses), so a better sampler counts too;
//     the fastest is Tessera's figure.
// Mitsuba is optional and bench-only (`pip install mitsuba`); point --python
// at an interpreter that has it.
#include "lab/convergence_study.h"
#include "lab/equal_error.h"
#include "lab/number_format.h"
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
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

using namespace tessera;
namespace fs = std::filesystem;

constexpr const char* kHelp = R"(usage: tessera_peer_bench [options]

Times Mitsuba 3 and Tessera on the profiling setup (500x500, 9 spp, depth 10,
1 thread) in one run, and the render time each needs for equal error:
Mitsuba's (independent sampler) at 9 spp, Tessera's for that relMSE with each
sampler of --samplers (a ladder of square strata, 1x1 ... 8x8, read off in
log relMSE against log seconds between the rungs that bracket it, never
extrapolated), and the ratio Mitsuba / Tessera for the fastest sampler.

options:
  --python PY          interpreter with the mitsuba module (default $TESSERA_MITSUBA_PYTHON, else python3)
  --mitsuba-script F   default ../shared/tools/mitsuba_render.py beside the source tree
  --mitsuba-scene DIR  default scenes/refs/mitsuba-cornell-bunny
  --scene F            default scenes/cornell-bunny.gltf
  --reference F        default scenes/refs/cornell-bunny-500-d10.exr
  --rounds N           interleaved rounds for the time ratio (default 3)
  --samplers A,B,...   Tessera's samplers for the equal-error ladder (default
                       tessera converge's: @DEFAULTS@)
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
                    const RgbImage& reference, int spp, int depth) {
  const fs::path out = fs::temp_directory_path() / ("tessera_peer_" + std::to_string(getpid()) + ".exr");
  const std::string cmd = quote(python) + " " + quote(script) + " " + quote(scene_dir) + " " + quote(out.string()) +
                          " --size " + std::to_string(reference.width) + " --spp " + std::to_string(spp) +
                          " --depth " + std::to_string(depth) + " --threads 1 2>&1";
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

/// Tessera's ladder for one sampler: square strata 1x1, 2x2 … 8x8, up to the
/// first rung at or below `target` relMSE.
std::vector<Rung> ladder_to(ArenaPool& pool, const Scene& scene, RenderConfig cfg, const RgbImage& reference,
                            double target) {
  std::vector<Rung> ladder;
  for (int k : {1, 2, 3, 4, 6, 8}) {
    cfg.spp = {k, k};
    ladder.push_back({k * k, run_tessera(pool, scene, cfg, reference)});
    std::fprintf(stderr, "ladder %s %d spp: %.3f s, relMSE %.5f\n", std::string(sampler_type_name(cfg.sampler)).c_str(),
                 k * k, ladder.back().run.seconds, ladder.back().run.relmse);
    if (ladder.back().run.relmse <= target) break;
  }
  return ladder;
}

TimeToError seconds_to(const std::vector<Rung>& ladder, double target) {
  std::vector<ErrorAtTime> curve;
  for (const Rung& r : ladder) curve.push_back({r.run.seconds, r.run.relmse});
  return time_to_error(curve, target);
}

std::vector<SamplerType> parse_samplers(const std::string& list) {
  std::vector<SamplerType> out;
  std::stringstream ss(list);
  for (std::string name; std::getline(ss, name, ',');) {
    const auto t = parse_sampler_type(name);
    if (!t) throw std::invalid_argument("--samplers: unknown sampler '" + name + "'");
    out.push_back(*t);
  }
  if (out.empty()) throw std::invalid_argument("--samplers: no sampler");
  return out;
}

std::string help_text() {
  std::string h = kHelp;
  const std::string key = "@DEFAULTS@";
  return h.replace(h.find(key), key.size(), sampler_list(kDefaultConvergeSamplers));
}

/// One sampler's time to Mitsuba's error, and how many times faster than Mitsuba that is.
struct EqualError {
  SamplerType sampler;
  std::vector<Rung> ladder;
  TimeToError time;
  std::optional<double> ratio;  ///< Mitsuba's seconds / Tessera's, when reached
};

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
  std::vector<SamplerType> samplers(kDefaultConvergeSamplers.begin(), kDefaultConvergeSamplers.end());
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(help_text().c_str(), stdout);
      return 0;
    } else if (a == "--python") python = value();
    else if (a == "--mitsuba-script") script = value();
    else if (a == "--mitsuba-scene") mitsuba_scene = value();
    else if (a == "--scene") scene_path = value();
    else if (a == "--reference") reference_path = value();
    else if (a == "--rounds") rounds = std::max(1, std::atoi(value().c_str()));
    else if (a == "--samplers") samplers = parse_samplers(value());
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
    const PeerRun m = run_mitsuba(python, script, mitsuba_scene, reference, setup_spp, setup.max_depth);
    const PeerRun t = run_tessera(pool, scene, setup, reference);
    mitsuba_s.push_back(m.seconds);
    mitsuba_err.push_back(m.relmse);
    tessera_s.push_back(t.seconds);
    tessera_err.push_back(t.relmse);
    std::fprintf(stderr, "round %d: mitsuba %.3f s, tessera %.3f s\n", r + 1, m.seconds, t.seconds);
  }
  const double mitsuba_relmse = median(mitsuba_err);
  const double ms = median(mitsuba_s), ts = median(tessera_s);

  // Tessera's error ladders (square strata, like the profiling setup's 3x3).
  std::vector<EqualError> equal;
  for (const SamplerType s : samplers) {
    RenderConfig c = setup;
    c.sampler = s;
    EqualError e{s, ladder_to(pool, scene, c, reference, mitsuba_relmse), {}, std::nullopt};
    e.time = seconds_to(e.ladder, mitsuba_relmse);
    if (e.time.reached()) e.ratio = ms / e.time.seconds;
    equal.push_back(e);
  }
  const EqualError* best = nullptr;
  for (const EqualError& e : equal)
    if (e.time.reached() && (!best || e.time.seconds < best->time.seconds)) best = &e;

  nlohmann::json methods = nlohmann::json::array();
  for (const EqualError& e : equal) {
    nlohmann::json lj = nlohmann::json::array();
    for (const Rung& r : e.ladder) lj.push_back({{"spp", r.spp}, {"seconds", r.run.seconds}, {"relmse", r.run.relmse}});
    methods.push_back({{"sampler", std::string(sampler_type_name(e.sampler))},
                       {"seconds", e.time.reached() ? nlohmann::json(e.time.seconds) : nlohmann::json()},
                       {"status", std::string(crossing_name(e.time.crossing))},
                       {"ratio_mitsuba_over_tessera", e.ratio ? nlohmann::json(*e.ratio) : nlohmann::json()},
                       {"ladder", lj}});
  }
  nlohmann::json out = {
      {"setup", {{"width", setup.width}, {"height", setup.height}, {"spp", setup_spp}, {"max_depth", setup.max_depth},
                 {"threads", 1}, {"sampler", std::string(sampler_type_name(setup.sampler))}, {"rounds", rounds}}},
      {"mitsuba", {{"sampler", "independent"}, {"median_render_seconds", ms}, {"relmse", mitsuba_relmse},
                   {"render_seconds", mitsuba_s}}},
      {"tessera", {{"median_render_seconds", ts}, {"relmse", median(tessera_err)}, {"render_seconds", tessera_s}}},
      {"ratio_mitsuba_over_tessera", ms / ts},
      {"equal_error",
       {{"target_relmse", mitsuba_relmse},
        {"mitsuba_seconds", ms},
        {"methods", methods},
        {"best_sampler", best ? nlohmann::json(std::string(sampler_type_name(best->sampler))) : nlohmann::json()},
        {"tessera_seconds", best ? nlohmann::json(best->time.seconds) : nlohmann::json()},
        {"ratio_mitsuba_over_tessera", best ? nlohmann::json(*best->ratio) : nlohmann::json()}}},
  };
  if (json) {
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf("profiling setup (%dx%d, %d spp, depth %d, 1 thread), %d interleaved rounds, medians\n", setup.width,
              setup.height, setup_spp, setup.max_depth, rounds);
  std::printf("  mitsuba 3  %8.3f s  relMSE %.5f  (independent)\n", ms, mitsuba_relmse);
  std::printf("  tessera    %8.3f s  relMSE %.5f  (%s)\n", ts, median(tessera_err),
              std::string(sampler_type_name(setup.sampler)).c_str());
  std::printf("  render time ratio mitsuba / tessera: %.2f\n", ms / ts);
  std::printf("\ntime to mitsuba's relMSE %.5f against the reference (mitsuba: %.3f s at %d spp; tessera: a ladder of\n"
              "square strata per sampler, log-log between the rungs that bracket it)\n",
              mitsuba_relmse, ms, setup_spp);
  std::printf("  %-16s %10s %20s\n", "sampler", "seconds", "mitsuba / tessera");
  for (const EqualError& e : equal)
    std::printf("  %-16s %10s %20s\n", std::string(sampler_type_name(e.sampler)).c_str(),
                e.time.reached() ? format_g(e.time.seconds).c_str() : std::string(crossing_name(e.time.crossing)).c_str(),
                e.ratio ? format_g(*e.ratio).c_str() : "n/a");
  if (best)
    std::printf("  equal error: mitsuba %.3f s, tessera %.3f s (%s): mitsuba / tessera %.2f\n", ms, best->time.seconds,
                std::string(sampler_type_name(best->sampler)).c_str(), *best->ratio);
  else
    std::printf("  equal error: no sampler reached mitsuba's relMSE within the ladder\n");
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
