// Budgets that are used: renders the scene `--runs` times (seeds 0, 1, …) at
// each time limit and at each relMSE target against the reference, and
// reports how much of each time limit the render used (render_seconds /
// time_limit_s: the rule aims at 90–100%) and how close to each target it
// stopped (true relMSE / target: the rule aims at 0.9–1.1).
#include "bench/bench_util.h"
#include "io/exr_io.h"
#include "io/gltf_loader.h"
#include "scheduler/render_scene.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace tessera;

constexpr const char* kHelp = R"(usage: tessera_budget_bench [options]

Renders the scene --runs times (seeds 0, 1, ...) at each time limit and each
relMSE target, and reports the share of each time limit used and the true
relMSE over each target at the stop.

options:
  --scene F        default scenes/cornell-bunny.gltf
  --reference F    default scenes/refs/cornell-bunny-500-d10.exr (its size is the render's)
  --budgets LIST   time limits in seconds (default 1,2,5,10; "" = none)
  --targets LIST   relMSE targets (default 1e-2,3e-3; "" = none)
  --runs N         renders per budget and per target (default 20)
  --set KEY=JSON   a config key for every render (repeatable; default the
                   profiling setup: 3x3 spp, depth 10, 1 thread)
  --json           one JSON document on stdout instead of the table
)";

std::vector<double> parse_list(const std::string& s, const std::string& what) {
  std::vector<double> v;
  size_t i = 0;
  while (i < s.size()) {
    const size_t j = std::min(s.find(',', i), s.size());
    size_t used = 0;
    const double x = std::stod(s.substr(i, j - i), &used);
    if (used != j - i || !(x > 0.0)) throw std::invalid_argument(what + ": expected positive numbers, got '" + s + "'");
    v.push_back(x);
    i = j + 1;
  }
  return v;
}

struct Spread {
  double min = 0, median = 0, max = 0;
  int within = 0;  ///< runs inside the aimed range
};

Spread spread(const std::vector<double>& v, double lo, double hi) {
  Spread s;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  s.median = bench::median(v);
  for (double x : v) s.within += x >= lo && x <= hi;
  return s;
}

nlohmann::json to_json(const Spread& s) {
  return {{"min", s.min}, {"median", s.median}, {"max", s.max}, {"within", s.within}};
}

int run(int argc, char** argv) {
  const std::string src = TESSERA_SOURCE_DIR;
  std::string scene_path = src + "/scenes/cornell-bunny.gltf";
  std::string reference_path = src + "/scenes/refs/cornell-bunny-500-d10.exr";
  std::vector<double> budgets{1, 2, 5, 10}, targets{1e-2, 3e-3};
  int runs = 20;
  bool json = false;
  RenderConfig base;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kHelp, stdout);
      return 0;
    } else if (a == "--scene") scene_path = value();
    else if (a == "--reference") reference_path = value();
    else if (a == "--budgets") budgets = parse_list(value(), "--budgets");
    else if (a == "--targets") targets = parse_list(value(), "--targets");
    else if (a == "--runs") runs = std::max(1, std::stoi(value()));
    else if (a == "--set") {
      const std::string kv = value();
      const size_t eq = kv.find('=');
      if (eq == std::string::npos) throw std::invalid_argument("--set expects KEY=JSON, got '" + kv + "'");
      base.set(kv.substr(0, eq), nlohmann::json::parse(kv.substr(eq + 1)));
    } else if (a == "--json") json = true;
    else throw std::invalid_argument("unknown option " + a);
  }
  const RgbImage reference = read_image(reference_path);
  const Scene scene = load_gltf_file(scene_path);
  base.width = reference.width;
  base.height = reference.height;
  ArenaPool pool;
  RenderCallbacks cb;
  cb.reference = &reference;

  nlohmann::json doc{{"cpu", bench::cpu_model()}, {"scene", scene_path}, {"runs", runs}, {"threads", base.threads}};
  if (!json)
    std::printf("%s, %d thread(s), %d runs each\n\n%-10s %8s %8s %8s %10s %10s\n", bench::cpu_model().c_str(),
                base.threads, runs, "limit s", "used min", "median", "max", "in 90-100%", "spp median");
  for (const double limit : budgets) {
    std::vector<double> used, spp;
    for (int r = 0; r < runs; ++r) {
      RenderConfig c = base;
      c.time_limit_s = limit;
      c.seed = uint64_t(r);
      const RenderResult res = render_scene(pool, scene, c, cb);
      used.push_back(res.stats.render_seconds / limit);
      spp.push_back(res.stats.spp_mean);
    }
    const Spread s = spread(used, 0.9, 1.0);
    doc["time_limits"].push_back({{"limit_s", limit}, {"used", to_json(s)}, {"spp_mean_median", bench::median(spp)}});
    if (!json)
      std::printf("%-10g %8.3f %8.3f %8.3f %7d/%-2d %10.1f\n", limit, s.min, s.median, s.max, s.within, runs,
                  bench::median(spp));
  }
  if (!json)
    std::printf("\n%-10s %8s %8s %8s %10s %10s\n", "target", "true/tgt", "median", "max", "in 0.9-1.1", "seconds");
  for (const double target : targets) {
    std::vector<double> ratio, est_ratio, seconds;
    for (int r = 0; r < runs; ++r) {
      RenderConfig c = base;
      c.target_relmse = target;
      c.seed = uint64_t(r);
      const RenderResult res = render_scene(pool, scene, c, cb);
      ratio.push_back(res.stats.relmse.value_or(0.0) / target);
      if (res.stats.est_relmse) est_ratio.push_back(*res.stats.est_relmse / target);
      seconds.push_back(res.stats.render_seconds);
    }
    const Spread s = spread(ratio, 0.9, 1.1);
    doc["targets"].push_back({{"target", target},
                              {"true_over_target", to_json(s)},
                              {"est_over_target_median", est_ratio.empty() ? 0.0 : bench::median(est_ratio)},
                              {"seconds_median", bench::median(seconds)}});
    if (!json)
      std::printf("%-10g %8.3f %8.3f %8.3f %7d/%-2d %10.2f\n", target, s.min, s.median, s.max, s.within, runs,
                  bench::median(seconds));
  }
  if (json) std::printf("%s\n", doc.dump(2).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tessera::bench::run_main("tessera_budget_bench", argc, argv, run); }
