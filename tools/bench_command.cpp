/// `tessera bench`: argument parsing only; the benchmarks live in bench/.
#include "tools/bench_sampler_command.h"
#include "tools/cli_args.h"
#include "tools/cli_common.h"
#include "bench/build_bench.h"
#include "bench/limit_bench.h"
#include "bench/scene_set.h"
#include "io/gltf_loader.h"
#include "io/output_files.h"
#include "bench/render_bench.h"
#include "bench/tlas_model_bench.h"
#include "bench/traverse_bench.h"

#include <cstdio>
#include <cstring>

namespace tessera::cli {
namespace {

constexpr const char* kBenchHelp = R"(usage: tessera bench KIND [options]

kinds:
  sampler          ns per sample dimension per sampler, optionally a render
                   per sampler (tessera bench sampler --help: its own options)
  traverse SCENE   time every accel (and Embree, when built with it) on one
                   ray set recorded from the path tracer, 1 thread
  render [SCENE]   the profiling setup (config defaults, 1 thread) per
                   accel and sampler, with time ratios (default scene:
                   scenes/cornell-bunny.gltf)
  build SCENE      accel build time per layout, 1 thread and all cores
  limit [SCENE]    the render (config defaults, 1 thread) against Embree
                   tracing exactly its rays alone, and the render's split
                   into traversal and the rest (default scene:
                   scenes/cornell-bunny.gltf; needs Embree at build time)
  tlas-model       measure the TLAS cost model's constants

options:
  --rays KIND        traverse: primary | bounce | shadow (default primary)
  --count N          traverse: rays in the set (default 250000); tlas-model: rays
  --runs R           timed runs, interleaved; the median is reported (default:
                     traverse 5, render 1, build 9, tlas-model 5)
  --accel LIST       comma-separated: bvh2,bvh4,bvh8 (default all)
  --tlas MODE        traverse: off | on | auto | both (off and on) (default auto)
  --embree LAYOUT    traverse: auto | flat | instanced | off (default auto:
                     flat below 20 M instanced triangles)
  --sampler LIST     render: comma-separated sampler names (default: the config's)
  --scenes LIST      render, limit: these benchmark scenes instead of SCENE,
                     each with its own setup (size, strata, depth; 1 thread)
                     under --config / --set: @SCENES@
  --config FILE      the render config (JSON) used to record rays / to render
  --set KEY=JSON     override one config key (repeatable)
  --save-rays FILE   traverse: also write the ray set (7 floats per ray)
  --moller           traverse: also time bvh8 with Moller-Trumbore triangles
                     (not watertight: what the watertight test costs)
  --json             print the JSON document instead of the table
  --out FILE         also write the JSON document to FILE
  -h, --help         this text
)";

std::string bench_help() {
  std::string h = kBenchHelp;
  const std::string key = "@SCENES@";
  return h.replace(h.find(key), key.size(), bench::bench_scene_names());
}

void emit(const nlohmann::json& j, const std::string& table, bool json, const std::string& out) {
  if (!out.empty()) {
    StagedOutputs staged;
    staged.stage_text(out, j.dump(2) + "\n");
    staged.commit();
  }
  if (json) std::printf("%s\n", j.dump(2).c_str());
  else std::fputs(table.c_str(), stdout);
}

}  // namespace

int run_bench(int argc, char** argv) {
  if (argc < 1)
    throw UsageError("bench needs a kind: traverse, build, render, limit, tlas-model or sampler (see tessera bench --help)");
  if (!std::strcmp(argv[0], "-h") || !std::strcmp(argv[0], "--help")) {
    std::fputs(bench_help().c_str(), stdout);
    return 0;
  }
  const std::string kind = argv[0];
  if (kind == "sampler") return run_bench_sampler(argc - 1, argv + 1);
  if (kind != "traverse" && kind != "render" && kind != "build" && kind != "limit" && kind != "tlas-model")
    throw UsageError("unknown benchmark '" + kind + "' (see tessera bench --help)");
  std::string scene_path, config_path, out_path, save_rays, rays = "primary", tlas = "auto", embree = "auto",
      scene_names;
  std::vector<std::string> sets, accels, samplers;
  size_t count = 0;
  int runs = 0;
  bool json = false, moller = false;
  for (ArgCursor args(argc, argv, "bench", 1); args.next();) {
    const std::string& a = args.arg();
    if (args.help()) {
      std::fputs(bench_help().c_str(), stdout);
      return 0;
    } else if (a == "--rays") rays = args.value();
    else if (a == "--count") count = size_t(parse_int(args.value(), a, 1, 1 << 28));
    else if (a == "--runs") runs = parse_int(args.value(), a, 1, 1000);
    else if (a == "--accel") accels = split_list(args.value(), a);
    else if (a == "--tlas") tlas = args.value();
    else if (a == "--embree") embree = args.value();
    else if (a == "--sampler") samplers = split_list(args.value(), a);
    else if (a == "--scenes") scene_names = args.value();
    else if (a == "--config") config_path = args.value();
    else if (a == "--set") sets.push_back(args.value());
    else if (a == "--save-rays") save_rays = args.value();
    else if (a == "--json") json = true;
    else if (a == "--moller") moller = true;
    else if (a == "--out") out_path = args.value();
    else if (kind == "tlas-model") args.unknown();  // it takes no scene
    else args.positional(scene_path);
  }

  check_optional_output(out_path, "--out");
  check_optional_output(save_rays, "--save-rays");

  if (kind == "tlas-model") {
    const nlohmann::json j = bench::run_tlas_model_bench(count ? count : 200000, runs ? runs : 5);
    emit(j, bench::tlas_model_table(j), json, out_path);
    return 0;
  }
  std::vector<AccelType> accel_types;
  for (const std::string& s : accels) {
    const auto t = parse_accel_type(s);
    if (!t) throw UsageError("--accel: unknown accel '" + s + "' (bvh2, bvh4, bvh8)");
    accel_types.push_back(*t);
  }
  bench::RenderBenchOptions render_opt;
  if (!accel_types.empty()) render_opt.accels = accel_types;
  for (const std::string& s : samplers) {
    const auto t = parse_sampler_type(s);
    if (!t) throw UsageError("--sampler: unknown sampler '" + s + "'");
    render_opt.samplers.push_back(*t);
  }
  if (runs) render_opt.runs = runs;
  if (kind == "limit" && !bench::embree_compiled_in())
    throw UsageError("limit: this build has no Embree to compare with (install libembree-dev and reconfigure)");
  // bench render and bench limit, on one scene: the JSON and its table.
  const auto render_or_limit = [&](const std::string& path, const RenderConfig& cfg) -> std::pair<nlohmann::json, std::string> {
    LoadOptions lo;
    lo.scene_index = cfg.scene_index;
    const Scene scene = load_gltf_file(path, lo);
    if (kind == "limit") {
      nlohmann::json j = bench::run_limit_bench(path, scene, cfg);
      return {j, bench::limit_table(j)};
    }
    bench::RenderBenchOptions opt = render_opt;
    opt.cfg = cfg;
    nlohmann::json j = bench::run_render_bench(path, scene, opt);
    return {j, bench::render_table(j)};
  };
  if (!scene_names.empty()) {
    if (kind != "render" && kind != "limit") throw UsageError("--scenes is for bench render and bench limit");
    if (!scene_path.empty()) throw UsageError("give a SCENE or --scenes, not both");
    std::vector<const bench::BenchScene*> list;
    try {
      list = bench::bench_scene_list(scene_names);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--scenes: ") + e.what());
    }
    nlohmann::json all = nlohmann::json::array();
    std::string tables;
    for (const bench::BenchScene* b : list) {
      const auto [j, table] = render_or_limit(b->gltf, load_config(bench::bench_setup(*b), config_path, sets));
      tables += (tables.empty() ? "" : "\n") + b->name + ": " + b->what + "\n" + table;
      all.push_back(nlohmann::json{{"bench_scene", b->name}, {"result", j}});
    }
    emit(nlohmann::json{{"scenes", all}}, tables, json, out_path);
    return 0;
  }
  if (scene_path.empty()) {
    if (kind != "render" && kind != "limit") throw UsageError("missing the scene file (see tessera bench --help)");
    scene_path = "scenes/cornell-bunny.gltf";
  }
  const RenderConfig cfg = load_config(config_path, sets);
  if (kind == "render" || kind == "limit") {
    const auto [j, table] = render_or_limit(scene_path, cfg);
    emit(j, table, json, out_path);
    return 0;
  }
  LoadOptions lo;
  lo.scene_index = cfg.scene_index;
  const Scene scene = load_gltf_file(scene_path, lo);

  if (kind == "build") {
    TlasMode mode = TlasMode::Auto;
    if (tlas == "off") mode = TlasMode::Off;
    else if (tlas == "on") mode = TlasMode::On;
    else if (tlas != "auto") throw UsageError("--tlas for build expects off, on or auto, got '" + tlas + "'");
    const nlohmann::json j = bench::run_build_bench(
        scene_path, scene, accel_types.empty() ? std::vector<AccelType>{AccelType::Bvh2, AccelType::Bvh4, AccelType::Bvh8} : accel_types,
        mode, runs ? runs : 9);
    emit(j, bench::build_table(j), json, out_path);
    return 0;
  }
  bench::TraverseOptions opt;
  const auto k = bench::parse_ray_kind(rays);
  if (!k) throw UsageError("--rays expects primary, bounce or shadow, got '" + rays + "'");
  opt.kind = *k;
  if (count) opt.count = count;
  if (runs) opt.runs = runs;
  if (!accel_types.empty()) opt.accels = accel_types;
  if (tlas == "off") opt.tlas = {TlasMode::Off};
  else if (tlas == "on") opt.tlas = {TlasMode::On};
  else if (tlas == "auto") opt.tlas = {TlasMode::Auto};
  else if (tlas == "both") opt.tlas = {TlasMode::Off, TlasMode::On};
  else throw UsageError("--tlas expects off, on, auto or both, got '" + tlas + "'");
  if (embree != "auto" && embree != "flat" && embree != "instanced" && embree != "off")
    throw UsageError("--embree expects auto, flat, instanced or off, got '" + embree + "'");
  if (embree != "off" && embree != "auto" && !bench::embree_compiled_in())
    throw UsageError("--embree " + embree + ": this build has no Embree (install libembree-dev and reconfigure)");
  opt.embree = embree;
  opt.cfg = cfg;
  opt.save_rays = save_rays;
  opt.moller = moller;
  const nlohmann::json j = bench::run_traverse_bench(scene_path, scene, opt);
  emit(j, bench::traverse_table(j), json, out_path);
  return 0;
}

}  // namespace tessera::cli
