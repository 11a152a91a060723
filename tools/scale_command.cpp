/// `tessera scale`: thread scaling, its projection and the tile layout
/// comparison (the study is scheduler/scaling_study.h); this file parses,
/// prints and writes.
#include "tools/cli_args.h"
#include "tools/cli_common.h"
#include "io/gltf_loader.h"
#include "lab/scaling_study.h"

#include <cstdio>
#include <sstream>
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
  --tile-orders A,...   and tile orders: row-major, morton, spiral
  --csv FILE            the scaling table and projection as CSV
  --layout-csv FILE     the tile layout comparison as CSV
  --plot FILE.png       speed-up and efficiency plot (matplotlib)
  --config FILE, --set KEY=JSON   the render config, as for tessera render
  -h, --help            this text
)";

/// "lo" or "lo-hi" (snprintf: GCC 12 warns falsely on the string concatenation).
std::string range_text(size_t lo, size_t hi) {
  char buf[48];
  if (lo == hi) std::snprintf(buf, sizeof buf, "%zu", lo);
  else std::snprintf(buf, sizeof buf, "%zu-%zu", lo, hi);
  return buf;
}

TileOrder parse_order(const std::string& s) {
  if (s == "row-major") return TileOrder::RowMajor;
  if (s == "morton") return TileOrder::Morton;
  if (s == "spiral") return TileOrder::Spiral;
  throw UsageError("--tile-orders: unknown order '" + s + "' (row-major, morton, spiral)");
}

void print_projection_header() {
  std::printf("%8s %10s %9s %9s %9s %9s %14s %10s\n", "threads", "queue s", "speed-up", "queue eff", "LPT eff",
              "bound eff", "tiles/thread", "imbalance");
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
  for (ArgCursor args(argc, argv, "scale"); args.next();) {
    const std::string& a = args.arg();
    if (args.help()) {
      std::fputs(kScaleHelp, stdout);
      return 0;
    } else if (a == "--threads") threads = parse_int_list(args.value(), "--threads", 1, 1024);
    else if (a == "--project") projected = parse_int_list(args.value(), "--project", 1, 1 << 20);
    else if (a == "--repeat") repeats = parse_int(args.value(), "--repeat", 1, 100);
    else if (a == "--tile-sizes") tile_sizes = parse_int_list(args.value(), "--tile-sizes", 1, 4096);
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

  const RenderConfig cfg = load_config(config_path, sets);
  if (cfg.progressive()) throw UsageError("scale measures plain renders: unset time_limit_s and target_relmse");
  LoadOptions lo;
  lo.scene_index = cfg.scene_index;
  const Scene scene = load_gltf_file(scene_path, lo);
  ArenaPool pool;
  const LogFn log = [](const std::string& s) {
    std::fprintf(stderr, "%s\n", s.c_str());
  };

  const ScalingReport rep = run_scaling(pool, scene, cfg, threads, projected, repeats, log);
  std::printf("%8s %9s %9s %10s %9s %14s %10s %10s  %s\n", "threads", "seconds", "speed-up", "efficiency", "Mrays/s",
              "tiles/thread", "imbalance", "cores got", "image");
  for (size_t i = 0; i < rep.runs.size(); ++i) {
    const ScalingRun& r = rep.runs[i];
    const std::string tiles = range_text(r.tiles_min, r.tiles_max);
    std::printf("%8d %9.3f %9.3f %9.1f%% %9.2f %14s %10.3f %10.2f  %s\n", r.threads, r.seconds, r.speedup,
                100.0 * r.efficiency, r.mrays_per_second, tiles.c_str(), r.imbalance, r.cpu_cores,
                !r.difference.identical ? ("DIFFERS: " + r.difference.reason).c_str()
                : i == 0                ? "baseline"
                                        : "bit-identical");
  }
  std::printf("\nqueue overhead %.3g us per tile, start %.3g us (measured with empty tiles); %zu tiles of %d px, %s order\n",
              rep.overhead.per_tile * 1e6, rep.overhead.startup * 1e6, rep.tile_count, cfg.tile_size,
              std::string(tile_order_name(cfg.tile_order)).c_str());
  for (const ModelCheck& m : rep.checks) {
    std::printf("model check, %d threads: measured %.3f s with %.2f cores got; simulated %.3f s from the %d-thread "
                "tile costs (%+.1f%%), %.3f s from its own tile costs (%+.1f%%); its tiles cost %.3fx the CPU time\n",
                m.threads, m.measured, m.cores_got, m.predicted, rep.runs.front().threads, 100.0 * m.error(),
                m.predicted_own, 100.0 * m.error_own(), m.cost_ratio);
    if (m.predicted_adjusted() != m.predicted)
      std::printf("  with each thread on %.2f of a core (cores got / threads): simulated %.3f s (%+.1f%%)\n",
                  m.cores_got / m.threads, m.predicted_adjusted(), 100.0 * m.error_adjusted());
  }
  if (!rep.checks.empty() && rep.checks.front().cores_got < 0.9 * rep.checks.front().threads)
    std::printf("note: the runs got fewer cores than threads (other processes share this machine): wall-clock "
                "speed-ups here say little; the projection uses per-tile CPU time, which preemption does not inflate\n");
  std::printf("\nprojection from the %d-thread tile CPU costs (each thread on its own core, as fast as that run's):\n",
              rep.runs.front().threads);
  print_projection_header();
  for (const ProjectionRow& p : rep.projection) {
    const std::string tiles = range_text(p.tiles_min, p.tiles_max);
    const double one = p.greedy_efficiency * p.threads * p.greedy_seconds;
    std::printf("%8d %10.3f %9.2f %8.1f%% %8.1f%% %8.1f%% %14s %10.3f\n", p.threads, p.greedy_seconds,
                one / p.greedy_seconds, 100.0 * p.greedy_efficiency, 100.0 * p.lpt_efficiency,
                100.0 * one / (p.threads * p.bound_seconds), tiles.c_str(), p.imbalance);
  }

  std::ostringstream csv;
  csv << "source,threads,seconds,speedup,efficiency,mrays_per_s,tiles_min,tiles_max,imbalance,identical,cpu_cores\n";
  for (const ScalingRun& r : rep.runs)
    csv << "measured," << r.threads << ',' << format_g(r.seconds) << ',' << format_g(r.speedup) << ',' << format_g(r.efficiency) << ','
        << format_g(r.mrays_per_second) << ',' << r.tiles_min << ',' << r.tiles_max << ',' << format_g(r.imbalance) << ','
        << (r.difference.identical ? "yes" : "no") << ',' << format_g(r.cpu_cores) << '\n';
  for (const ProjectionRow& p : rep.projection) {
    const double one = p.greedy_efficiency * p.threads * p.greedy_seconds;
    csv << "dynamic-queue," << p.threads << ',' << format_g(p.greedy_seconds) << ',' << format_g(one / p.greedy_seconds) << ','
        << format_g(p.greedy_efficiency) << ",," << p.tiles_min << ',' << p.tiles_max << ',' << format_g(p.imbalance) << ",,\n";
    csv << "lpt," << p.threads << ',' << format_g(p.lpt_seconds) << ',' << format_g(one / p.lpt_seconds) << ','
        << format_g(p.lpt_efficiency) << ",,,,,,\n";
    csv << "lower-bound," << p.threads << ',' << format_g(p.bound_seconds) << ',' << format_g(one / p.bound_seconds) << ','
        << format_g(one / (p.threads * p.bound_seconds)) << ",,,,,,\n";
  }
  if (!csv_path.empty()) {
    write_text_file(csv_path, csv.str());
    std::printf("wrote %s\n", csv_path.c_str());
  }
  if (!plot_path.empty()) draw_plot("plot_scaling.py", csv.str(), plot_path);

  bool layouts_identical = true;
  if (!tile_sizes.empty() || !orders.empty()) {
    if (tile_sizes.empty()) tile_sizes = {cfg.tile_size};
    if (orders.empty()) orders = {cfg.tile_order};
    RenderConfig lc = cfg;
    lc.threads = *std::max_element(threads.begin(), threads.end());
    const std::vector<int> lp = {16, 64, 256};
    const auto layouts = compare_tile_layouts(pool, scene, lc, tile_sizes, orders, lp, repeats, log);
    std::printf("\ntile layouts at %d threads; projected dynamic-queue efficiency from each layout's own tile costs,\n"
                "and [same costs]: the first order's costs replayed in this order (the order's effect alone):\n",
                lc.threads);
    std::printf("%6s %10s %7s %9s %8s %8s %8s   %8s %8s %8s  %s\n", "tile", "order", "tiles", "seconds", "eff@16",
                "eff@64", "eff@256", "[@16", "@64", "@256]", "image");
    std::ostringstream lcsv;
    lcsv << "tile_size,order,threads,tiles,seconds,identical";
    for (const int t : lp) lcsv << ",efficiency_at_" << t;
    for (const int t : lp) lcsv << ",same_costs_efficiency_at_" << t;
    lcsv << '\n';
    for (const TileLayoutRun& l : layouts) {
      layouts_identical = layouts_identical && l.difference.identical;
      std::printf("%6d %10s %7zu %9.3f", l.tile_size, std::string(tile_order_name(l.order)).c_str(), l.tiles, l.seconds);
      for (const ProjectionRow& p : l.projection) std::printf(" %7.1f%%", 100.0 * p.greedy_efficiency);
      std::printf("  ");
      for (const ProjectionRow& p : l.projection_same_costs) std::printf(" %7.1f%%", 100.0 * p.greedy_efficiency);
      std::printf("  %s\n", l.difference.identical ? "identical" : ("DIFFERS: " + l.difference.reason).c_str());
      lcsv << l.tile_size << ',' << tile_order_name(l.order) << ',' << l.threads << ',' << l.tiles << ','
           << format_g(l.seconds) << ',' << (l.difference.identical ? "yes" : "no");
      for (const ProjectionRow& p : l.projection) lcsv << ',' << format_g(p.greedy_efficiency);
      for (const ProjectionRow& p : l.projection_same_costs) lcsv << ',' << format_g(p.greedy_efficiency);
      lcsv << '\n';
    }
    if (!layout_csv_path.empty()) {
      write_text_file(layout_csv_path, lcsv.str());
      std::printf("wrote %s\n", layout_csv_path.c_str());
    }
  }
  if (!rep.all_identical || !layouts_identical) {
    std::fprintf(stderr, "tessera scale: images differ between runs: the render is not deterministic\n");
    return 1;
  }
  return 0;
}

}  // namespace tessera::cli
