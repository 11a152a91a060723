/// `tessera scale`: thread scaling, its projection and the tile layout
/// comparison (the study is lab/scaling_study.h, its report lab/scaling_report.h);
/// this file parses arguments and writes files.
#include "tools/cli_args.h"
#include "tools/cli_common.h"
#include "io/gltf_loader.h"
#include "io/output_files.h"
#include "core/named_values.h"
#include "lab/scaling_report.h"
#include "tools/scale_ranks.h"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <thread>

namespace tessera::cli {
namespace {

constexpr const char* kScaleHelp = R"(usage: tessera scale SCENE [options]

Renders the same config at several thread counts, checks that every image is
bit-identical to the first (exit 1 if not), and reports seconds, speed-up,
parallel efficiency, Mrays/s, tiles per thread, load imbalance (busiest
thread's CPU busy time / the mean) and the cores the process actually got.
Then projects past this machine: the tile CPU costs recorded by the first
run are replayed through a simulation of the
dynamic tile queue (tiles in list order to whichever thread is free first,
plus the queue's own per-tile cost, measured) and of LPT (longest tile first)
for each --project count; measured runs are checked against the simulation.

options:
  --threads A,B,...     thread counts (default 1, 2, 4 ... up to the cores)
  --project A,B,...     projected thread counts (default 1, 2, 4 ... 256)
  --repeat N            render each count N times, keep the fastest (default 1)
  --tile-sizes A,B,...  also compare tile sizes (at the largest --threads)
  --tile-orders A,...   and tile orders (those of the tile_order config key)
  --ranks A,B,...       also render across MPI ranks: `tessera render --mpi`
                        under the launcher once per count (one mpirun job has
                        one size), `threads` (config) threads per rank; checked
                        bit-identical, against the rank model (one queue for
                        rank 0's threads and the other ranks, each remote tile
                        costing rank 0's MPI thread its transfer: latency and
                        bandwidth as the runs measured them), then projected
  --project-ranks A,... rank counts the model projects to (default 2, 4 ... 1024)
  --project-rank-threads A,...
                        threads per rank it projects at (default: the runs', and 16)
  --mpirun CMD          the launcher, {ranks} standing for the count (default
                        "mpirun --bind-to none --oversubscribe -np {ranks}";
                        e.g. "srun --mpi=pmix -n {ranks}" under Slurm)
  --csv FILE            the scaling table and projection as CSV (a ranks column)
  --layout-csv FILE     the tile layout comparison as CSV
  --plot FILE.png       speed-up and efficiency plot (matplotlib)
  --config FILE, --set KEY=JSON   the render config, as for tessera render
  -h, --help            this text
)";

TileOrder parse_order(const std::string& s) {
  if (const std::optional<TileOrder> o = parse_tile_order(s)) return *o;
  throw UsageError("--tile-orders: unknown order '" + s + "' (" + quoted_choices(kTileOrders) + ")");
}

}  // namespace

int run_scale(int argc, char** argv) {
  std::string scene_path, csv_path, layout_csv_path, plot_path, config_path;
  std::vector<std::string> sets;
  std::vector<int> threads = doubling_up_to(int(std::max(1u, std::thread::hardware_concurrency())));
  std::vector<int> projected = doubling_up_to(256);
  std::vector<int> tile_sizes;
  std::vector<TileOrder> orders;
  int repeats = 1;
  RankSweep sweep;
  sweep.projected_ranks = doubling_up_to(1024);
  sweep.projected_ranks.erase(sweep.projected_ranks.begin());  // 1 rank is the thread projection above
  for (ArgCursor args(argc, argv, "scale"); args.next();) {
    const std::string& a = args.arg();
    if (args.help()) {
      std::fputs(kScaleHelp, stdout);
      return 0;
    } else if (a == "--threads") threads = parse_int_list(args.value(), "--threads", 1, 1024);
    else if (a == "--project") projected = parse_int_list(args.value(), "--project", 1, 1 << 20);
    else if (a == "--repeat") repeats = parse_int(args.value(), "--repeat", 1, 100);
    else if (a == "--ranks") sweep.ranks = parse_int_list(args.value(), "--ranks", 1, 4096);
    else if (a == "--project-ranks") sweep.projected_ranks = parse_int_list(args.value(), "--project-ranks", 1, 1 << 20);
    else if (a == "--project-rank-threads")
      sweep.projected_threads = parse_int_list(args.value(), "--project-rank-threads", 1, 1024);
    else if (a == "--mpirun") {
      sweep.launcher = args.value();
      if (sweep.launcher.find_first_not_of(' ') == std::string::npos) throw UsageError("--mpirun expects a command");
    } else if (a == "--tile-sizes") tile_sizes = parse_int_list(args.value(), "--tile-sizes", 1, 4096);
    else if (a == "--tile-orders") {
      for (const std::string& o : split_list(args.value(), "--tile-orders")) orders.push_back(parse_order(o));
    } else if (a == "--csv") csv_path = args.value();
    else if (a == "--layout-csv") layout_csv_path = args.value();
    else if (a == "--plot") plot_path = args.value();
    else if (a == "--config") config_path = args.value();
    else if (a == "--set") sets.push_back(args.value());
    else args.positional(scene_path);
  }
  if (scene_path.empty()) throw UsageError("missing the scene file (see tessera scale --help)");

  check_optional_output(csv_path, "--csv");
  check_optional_output(layout_csv_path, "--layout-csv");
  check_optional_output(plot_path, "--plot");

  const RenderConfig cfg = load_config(config_path, sets);
  if (cfg.progressive()) throw UsageError("scale measures plain renders: unset time_limit_s, target_relmse and adaptive");
  LoadOptions lo;
  lo.scene_index = cfg.scene_index;
  const Scene scene = load_gltf_file(scene_path, lo);
  ArenaPool pool;
  const LogFn log = [](const std::string& s) {
    std::fprintf(stderr, "%s\n", s.c_str());
  };

  const ScalingReport rep = run_scaling(pool, scene, cfg, threads, projected, repeats, log);
  std::fputs(scaling_report_text(rep, cfg).c_str(), stdout);
  std::string csv = scaling_report_csv(rep);
  bool ranks_identical = true;
  if (!sweep.ranks.empty()) {
    sweep.scene_path = scene_path;
    sweep.config_path = config_path;
    sweep.sets = sets;
    if (sweep.projected_threads.empty()) sweep.projected_threads = {cfg.resolved_threads(), 16};
    const RankStudy study = run_rank_sweep(sweep, cfg, rep.runs.front(), rep.overhead.per_tile);
    std::fputs(rank_study_text(study).c_str(), stdout);
    const auto one = std::find_if(rep.runs.begin(), rep.runs.end(), [](const ScalingRun& r) { return r.threads == 1; });
    const std::vector<double>& costs = rep.runs.front().tile_costs;
    csv += rank_study_csv_rows(study, one != rep.runs.end() ? one->seconds
                                                            : std::accumulate(costs.begin(), costs.end(), 0.0));
    for (const RankRun& r : study.runs) ranks_identical = ranks_identical && r.identical;
  }
  // Both tables appear together, once both are complete.
  StagedOutputs out;
  if (!csv_path.empty()) out.stage_text(csv_path, csv);

  bool layouts_identical = true;
  if (!tile_sizes.empty() || !orders.empty()) {
    if (tile_sizes.empty()) tile_sizes = {cfg.tile_size};
    if (orders.empty()) orders = {cfg.tile_order};
    RenderConfig lc = cfg;
    lc.threads = *std::max_element(threads.begin(), threads.end());
    const auto layouts = compare_tile_layouts(pool, scene, lc, tile_sizes, orders, kLayoutProjectedThreads, repeats, log);
    std::fputs(tile_layouts_text(layouts, lc.threads).c_str(), stdout);
    for (const TileLayoutRun& l : layouts) layouts_identical = layouts_identical && l.difference.identical;
    if (!layout_csv_path.empty()) out.stage_text(layout_csv_path, tile_layouts_csv(layouts));
  }
  out.commit();
  for (const std::string* p : {&csv_path, &layout_csv_path})
    if (!p->empty()) std::printf("wrote %s\n", p->c_str());
  if (!plot_path.empty()) draw_plot("plot_scaling.py", csv, plot_path);
  if (!rep.all_identical || !layouts_identical || !ranks_identical) {
    std::fprintf(stderr, "tessera scale: images differ between runs: the render is not deterministic\n");
    return 1;
  }
  return 0;
}

}  // namespace tessera::cli
