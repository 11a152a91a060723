// Tessera beside a peer renderer (Mitsuba 3) on the benchmark scenes
// (bench/scene_set.h: the profiling setup, cornell-bunny 500², 3×3 spp,
// depth 10, and the open scenes), in one run:
//  1. render time at equal spp, 1 thread: Mitsuba's script (render only, its
//     own timer) and Tessera's render_seconds, interleaved round by round
//     and scene by scene, ratio of medians per scene (the project's target:
//     Mitsuba / Tessera >= 3 at equal spp, >= 10 at equal error);
//  2. for a scene with a reference, time to equal error: Mitsuba's relMSE at
//     the setup's spp against the reference (its render time is its time to
//     that error), and the render time Tessera needs for the same relMSE
//     with each of `tessera converge`'s default samplers (a ladder of spp,
//     read off by time_to_error, the rule converge uses), so a better sampler
//     counts too; the fastest is Tessera's figure.
// Mitsuba is optional and bench-only (`pip install mitsuba`); point --python
// at an interpreter that has it.
#include "bench/bench_util.h"
#include "bench/scene_set.h"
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
#include <sched.h>
#include <unistd.h>
#include <vector>

namespace {

using namespace tessera;
namespace fs = std::filesystem;

constexpr const char* kHelp = R"(usage: tessera_peer_bench [options]

Times Mitsuba 3 and Tessera at equal spp on each benchmark scene of --scenes
(1 thread, each scene's setup), interleaved round by round and scene by
scene, and, where the scene has a reference, the render time each needs for
equal error: Mitsuba's (independent sampler) at the setup's spp, Tessera's
for that relMSE with each sampler of --samplers (a ladder of square strata,
1x1 ... 8x8, read off in log relMSE against log seconds between the rungs
that bracket it, never extrapolated), and the ratio Mitsuba / Tessera for the
fastest sampler.

options:
  --scenes A,B,...     benchmark scenes (default cornell-bunny): @SCENES@
  --python PY          interpreter with the mitsuba module (default $TESSERA_MITSUBA_PYTHON, else python3)
  --rounds N           interleaved rounds for the time ratio (default 3)
  --samplers A,B,...   Tessera's samplers for the equal-error ladder (default
                       tessera converge's: @DEFAULTS@)
  --json               one JSON document on stdout instead of the table
)";

using bench::median;

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// The first CPU this process may run on (Mitsuba is pinned to it).
int one_cpu() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) return c;
  return 0;
}

struct PeerRun {
  double seconds = 0.0;
  double relmse = 0.0;
};

/// One Mitsuba render of the scene's setup at `spp`; its own timer covers the
/// render only. The relMSE against `reference`, when there is one.
PeerRun run_mitsuba(const std::string& python, const bench::BenchScene& b, const RgbImage* reference, int spp) {
  const std::string src = TESSERA_SOURCE_DIR;
  const fs::path out = fs::temp_directory_path() / ("tessera_peer_" + std::to_string(getpid()) + ".exr");
  // Pinned to one core: Mitsuba's scalar variants keep a pool of worker
  // threads whatever --threads says (measured: 1.7 cores busy with
  // --threads 1), so only the affinity makes it a 1-thread render.
  std::string cmd = "taskset -c " + std::to_string(one_cpu()) + " " + quote(python) + " " +
                    quote(src + "/" + b.mitsuba_script) + " " + quote(src + "/" + b.mitsuba_scene) + " " +
                    quote(out.string());
  for (const std::string& a : b.mitsuba_args) {
    cmd += ' ';
    cmd += quote(a);
  }
  cmd += " --spp " + std::to_string(spp) + " --depth " + std::to_string(b.max_depth) + " --threads 1 2>&1";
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
  if (reference) r.relmse = reference_error(read_image(out.string()), *reference).relmse;
  fs::remove(out);
  return r;
}

PeerRun run_tessera(ArenaPool& pool, const Scene& scene, RenderConfig cfg, const RgbImage* reference) {
  cfg.threads = 1;
  RenderCallbacks cb;
  cb.reference = reference;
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
    ladder.push_back({k * k, run_tessera(pool, scene, cfg, &reference)});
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
  const std::string key = "@DEFAULTS@", scenes = "@SCENES@";
  h.replace(h.find(key), key.size(), sampler_list(kDefaultConvergeSamplers));
  return h.replace(h.find(scenes), scenes.size(), bench::bench_scene_names());
}

/// One sampler's time to Mitsuba's error, and how many times faster than Mitsuba that is.
struct EqualError {
  SamplerType sampler;
  std::vector<Rung> ladder;
  TimeToError time;
  std::optional<double> ratio;  ///< Mitsuba's seconds / Tessera's, when reached
};

/// One scene's side of the comparison.
struct ScenePeer {
  const bench::BenchScene* bench;
  Scene scene;
  RenderConfig setup;
  std::optional<RgbImage> reference;
  std::vector<double> mitsuba_s, tessera_s, mitsuba_err, tessera_err;
  std::vector<EqualError> equal;
  const EqualError* best = nullptr;
};

nlohmann::json scene_json(const ScenePeer& p) {
  const double ms = median(p.mitsuba_s), ts = median(p.tessera_s);
  nlohmann::json out = {
      {"scene", p.bench->name},
      {"setup", {{"width", p.setup.width}, {"height", p.setup.height}, {"spp", p.setup.samples_per_pixel()},
                 {"max_depth", p.setup.max_depth}, {"threads", 1},
                 {"sampler", std::string(sampler_type_name(p.setup.sampler))}}},
      {"mitsuba", {{"sampler", "independent"}, {"median_render_seconds", ms}, {"render_seconds", p.mitsuba_s}}},
      {"tessera", {{"median_render_seconds", ts}, {"render_seconds", p.tessera_s}}},
      {"ratio_mitsuba_over_tessera", ms / ts}};
  if (!p.reference) return out;
  out["mitsuba"]["relmse"] = median(p.mitsuba_err);
  out["tessera"]["relmse"] = median(p.tessera_err);
  nlohmann::json methods = nlohmann::json::array();
  for (const EqualError& e : p.equal) {
    nlohmann::json lj = nlohmann::json::array();
    for (const Rung& r : e.ladder) lj.push_back({{"spp", r.spp}, {"seconds", r.run.seconds}, {"relmse", r.run.relmse}});
    methods.push_back({{"sampler", std::string(sampler_type_name(e.sampler))},
                       {"seconds", e.time.reached() ? nlohmann::json(e.time.seconds) : nlohmann::json()},
                       {"status", std::string(crossing_name(e.time.crossing))},
                       {"ratio_mitsuba_over_tessera", e.ratio ? nlohmann::json(*e.ratio) : nlohmann::json()},
                       {"ladder", lj}});
  }
  out["equal_error"] = {
      {"target_relmse", median(p.mitsuba_err)},
      {"mitsuba_seconds", ms},
      {"methods", methods},
      {"best_sampler", p.best ? nlohmann::json(std::string(sampler_type_name(p.best->sampler))) : nlohmann::json()},
      {"tessera_seconds", p.best ? nlohmann::json(p.best->time.seconds) : nlohmann::json()},
      {"ratio_mitsuba_over_tessera", p.best ? nlohmann::json(*p.best->ratio) : nlohmann::json()}};
  return out;
}

void print_scene(const ScenePeer& p) {
  const double ms = median(p.mitsuba_s), ts = median(p.tessera_s);
  std::printf("%s (%dx%d, %d spp, depth %d, 1 thread), medians:\n", p.bench->name.c_str(), p.setup.width,
              p.setup.height, p.setup.samples_per_pixel(), p.setup.max_depth);
  std::printf("  mitsuba 3  %8.3f s", ms);
  if (p.reference) std::printf("  relMSE %.5f", median(p.mitsuba_err));
  std::printf("  (independent)\n  tessera    %8.3f s", ts);
  if (p.reference) std::printf("  relMSE %.5f", median(p.tessera_err));
  std::printf("  (%s)\n  render time ratio mitsuba / tessera at equal spp: %.2f\n",
              std::string(sampler_type_name(p.setup.sampler)).c_str(), ms / ts);
  if (!p.reference) return;
  const double target = median(p.mitsuba_err);
  std::printf("  time to mitsuba's relMSE %.5f against the reference (mitsuba: %.3f s at %d spp; tessera: a ladder of\n"
              "  square strata per sampler, log-log between the rungs that bracket it)\n",
              target, ms, p.setup.samples_per_pixel());
  std::printf("    %-16s %10s %20s\n", "sampler", "seconds", "mitsuba / tessera");
  for (const EqualError& e : p.equal)
    std::printf("    %-16s %10s %20s\n", std::string(sampler_type_name(e.sampler)).c_str(),
                e.time.reached() ? format_g(e.time.seconds).c_str() : std::string(crossing_name(e.time.crossing)).c_str(),
                e.ratio ? format_g(*e.ratio).c_str() : "n/a");
  if (p.best)
    std::printf("  equal error: mitsuba %.3f s, tessera %.3f s (%s): mitsuba / tessera %.2f\n", ms, p.best->time.seconds,
                std::string(sampler_type_name(p.best->sampler)).c_str(), *p.best->ratio);
  else
    std::printf("  equal error: no sampler reached mitsuba's relMSE within the ladder\n");
}

int run(int argc, char** argv) {
  const std::string src = TESSERA_SOURCE_DIR;
  const char* env_py = std::getenv("TESSERA_MITSUBA_PYTHON");
  std::string python = env_py && *env_py ? env_py : "python3";
  std::string scene_names = "cornell-bunny";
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
    else if (a == "--scenes") scene_names = value();
    else if (a == "--rounds") rounds = std::max(1, std::atoi(value().c_str()));
    else if (a == "--samplers") samplers = parse_samplers(value());
    else if (a == "--json") json = true;
    else throw std::invalid_argument("unknown option " + a);
  }

  std::vector<ScenePeer> peers;
  for (const bench::BenchScene* b : bench::bench_scene_list(scene_names)) {
    if (b->mitsuba_script.empty()) throw std::invalid_argument(b->name + ": no Mitsuba twin (" + b->what + ")");
    ScenePeer p{b, load_gltf_file(src + "/" + b->gltf), bench::bench_setup(*b), std::nullopt, {}, {}, {}, {}, {}, nullptr};
    if (!b->reference.empty()) p.reference = read_image(src + "/" + b->reference);
    peers.push_back(std::move(p));
  }
  ArenaPool pool;
  for (int r = 0; r < rounds; ++r) {
    for (ScenePeer& p : peers) {
      const RgbImage* ref = p.reference ? &*p.reference : nullptr;
      const PeerRun m = run_mitsuba(python, *p.bench, ref, p.setup.samples_per_pixel());
      const PeerRun t = run_tessera(pool, p.scene, p.setup, ref);
      p.mitsuba_s.push_back(m.seconds);
      p.mitsuba_err.push_back(m.relmse);
      p.tessera_s.push_back(t.seconds);
      p.tessera_err.push_back(t.relmse);
      std::fprintf(stderr, "round %d, %s: mitsuba %.3f s, tessera %.3f s\n", r + 1, p.bench->name.c_str(), m.seconds,
                   t.seconds);
    }
  }
  // Tessera's error ladders (square strata, like the profiling setup's 3x3).
  for (ScenePeer& p : peers) {
    if (!p.reference) continue;
    const double target = median(p.mitsuba_err), ms = median(p.mitsuba_s);
    for (const SamplerType s : samplers) {
      RenderConfig c = p.setup;
      c.sampler = s;
      EqualError e{s, ladder_to(pool, p.scene, c, *p.reference, target), {}, std::nullopt};
      e.time = seconds_to(e.ladder, target);
      if (e.time.reached()) e.ratio = ms / e.time.seconds;
      p.equal.push_back(e);
    }
    for (const EqualError& e : p.equal)
      if (e.time.reached() && (!p.best || e.time.seconds < p.best->time.seconds)) p.best = &e;
  }

  if (json) {
    nlohmann::json scenes = nlohmann::json::array();
    for (const ScenePeer& p : peers) scenes.push_back(scene_json(p));
    std::printf("%s\n", nlohmann::json{{"cpu", bench::cpu_model()}, {"rounds", rounds}, {"scenes", scenes}}.dump(2).c_str());
    return 0;
  }
  std::printf("%s, %d interleaved rounds\n", bench::cpu_model().c_str(), rounds);
  for (const ScenePeer& p : peers) {
    std::printf("\n");
    print_scene(p);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tessera::bench::run_main("tessera_peer_bench", argc, argv, run); }
