/// `tessera bench sampler`: a thin front end over bench/sampler_bench.h.
#include "tools/bench_sampler_command.h"

#include "tools/cli_args.h"
#include "tools/cli_common.h"
#include "bench/sampler_bench.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace tessera::cli {
namespace {

constexpr const char* kBenchSamplerHelp = R"(usage: tessera bench sampler [options]

Times every sampler in one process, interleaved round by round, and prints
the median cost of one sample dimension (single thread, thread CPU time:
steadier than wall time on a shared machine). With --render it also renders
a scene once per sampler per round, between independent renders (the
config's defaults unless --config/--set say otherwise), and prints each
sampler's wall and CPU render time as a ratio to the independent sampler's.

options:
  --samplers A,B,...   which samplers (default: all)
  --rounds N           interleaved timing rounds (default 7)
  --dims N             dimensions drawn per pixel sample (default 32)
  --spp N              sample indices per pixel (default 16)
  --seed N             sampler seed (default 0)
  --render SCENE       also time renders of SCENE (e.g. scenes/cornell-bunny.gltf)
  --render-rounds N    interleaved render rounds (default 3)
  --config FILE        render config (JSON object)
  --set KEY=JSON       override one render config key (repeatable)
  --json               print JSON instead of a table
  -h, --help           this text
)";

uint64_t parse_seed(const std::string& v) {
  try {
    size_t used = 0;
    const unsigned long long n = std::stoull(v, &used);
    if (used == v.size() && !v.empty() && v[0] != '-') return n;
  } catch (const std::exception&) {
  }
  throw UsageError("--seed needs a non-negative integer, got '" + v + "'");
}

std::vector<SamplerType> parse_samplers(const std::string& list) {
  std::vector<SamplerType> out;
  std::stringstream ss(list);
  std::string name;
  while (std::getline(ss, name, ',')) {
    const auto t = parse_sampler_type(name);
    if (!t) throw UsageError("--samplers: unknown sampler '" + name + "'");
    out.push_back(*t);
  }
  if (out.empty()) throw UsageError("--samplers needs at least one sampler name");
  return out;
}

}  // namespace

int run_bench_sampler(int argc, char** argv) {
  bench::SamplerTimingOptions opt;
  std::vector<SamplerType> types(std::begin(kAllSamplerTypes), std::end(kAllSamplerTypes));
  std::string render_scene_path, config_path;
  std::vector<std::string> sets;
  int render_rounds = 3;
  bool json = false;
  for (ArgCursor args(argc, argv, "bench sampler"); args.next();) {
    const std::string& a = args.arg();
    if (args.help()) {
      std::fputs(kBenchSamplerHelp, stdout);
      return 0;
    } else if (a == "--samplers") types = parse_samplers(args.value());
    else if (a == "--rounds") opt.rounds = parse_int(args.value(), a, 1, (1 << 30) - 1);
    else if (a == "--dims") opt.dims = parse_int(args.value(), a, 1, (1 << 30) - 1);
    else if (a == "--spp") opt.samples_per_pixel = parse_int(args.value(), a, 1, (1 << 30) - 1);
    else if (a == "--seed") opt.seed = parse_seed(args.value());
    else if (a == "--render") render_scene_path = args.value();
    else if (a == "--render-rounds") render_rounds = parse_int(args.value(), a, 1, (1 << 30) - 1);
    else if (a == "--config") config_path = args.value();
    else if (a == "--set") sets.push_back(args.value());
    else if (a == "--json") json = true;
    else args.unknown();
  }

  // The config first: a bad key fails before any timing runs.
  const RenderConfig cfg = render_scene_path.empty() ? RenderConfig() : load_config(config_path, sets);
  const std::vector<bench::SamplerTiming> timings = bench::time_samplers(types, opt);
  std::vector<bench::RenderTiming> renders;
  if (!render_scene_path.empty()) renders = bench::time_renders(render_scene_path, cfg, types, render_rounds);

  if (json) {
    nlohmann::json j;
    j["options"] = {{"rounds", opt.rounds}, {"dims", opt.dims}, {"spp", opt.samples_per_pixel}, {"seed", opt.seed}};
    for (const auto& t : timings)
      j["samplers"].push_back({{"sampler", t.name},
                               {"ns_per_dim_path", t.ns_per_dim_path},
                               {"ns_per_dim_1d", t.ns_per_dim_1d},
                               {"ns_per_start", t.ns_per_start},
                               {"ns_per_dim_path_runs", t.path_runs}});
    if (!renders.empty()) {
      j["render"] = {{"scene", render_scene_path}, {"rounds", render_rounds}, {"config", cfg.to_json()}};
      for (const auto& r : renders)
        j["render"]["samplers"].push_back({{"sampler", sampler_type_name(r.type)},
                                           {"median_render_seconds", r.median_seconds},
                                           {"median_cpu_seconds", r.median_cpu_seconds},
                                           {"ratio_vs_independent", r.ratio_vs_independent},
                                           {"cpu_ratio_vs_independent", r.cpu_ratio_vs_independent},
                                           {"render_seconds", r.seconds},
                                           {"cpu_seconds", r.cpu_seconds}});
    }
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("sampler cost, 1 thread, median of %d interleaved rounds (%d dims per pixel sample)\n", opt.rounds,
              opt.dims);
  std::printf("%-16s %14s %12s %12s\n", "sampler", "ns/dim (path)", "ns/dim (1D)", "ns/start");
  for (const auto& t : timings)
    std::printf("%-16s %14.2f %12.2f %12.2f\n", t.name.c_str(), t.ns_per_dim_path,
                t.ns_per_dim_1d, t.ns_per_start);
  if (!renders.empty()) {
    std::printf("\nrender %s, %d thread(s), %dx%d, spp %dx%d, depth %d; median of %d interleaved rounds\n",
                render_scene_path.c_str(), cfg.resolved_threads(), cfg.width, cfg.height, cfg.spp[0], cfg.spp[1],
                cfg.max_depth, render_rounds);
    std::printf("%-16s %10s %10s %10s %10s\n", "sampler", "wall s", "wall ÷ ind", "CPU s", "CPU ÷ ind");
    for (const auto& r : renders)
      std::printf("%-16s %10.3f %10.3f %10.3f %10.3f\n", std::string(sampler_type_name(r.type)).c_str(),
                  r.median_seconds, r.ratio_vs_independent, r.median_cpu_seconds, r.cpu_ratio_vs_independent);
  }
  return 0;
}

}  // namespace tessera::cli
