/// `tessera converge`: error against time for several samplers (the study
/// itself is lab/convergence_study.h); this file parses, prints, writes.
#include "tools/cli_args.h"
#include "tools/cli_common.h"
#include "lab/number_format.h"
#include "lab/convergence_study.h"
#include "render/error_metrics.h"
#include "io/gltf_loader.h"
#include "io/output_files.h"
#include "io/reference_image.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <span>
#include <sstream>
#include <unistd.h>

namespace tessera::cli {
namespace {

constexpr const char* kConvergeHelp = R"(usage: tessera converge SCENE --reference REF.exr [options]

Renders the scene with each sampler at 1, 2, 4, 8 ... samples per pixel
(progressively: each image adds to the last) and measures its error against
the reference: MSE and relMSE (eps 0.01), efficiency = 1 / (relMSE * seconds),
and the slope of log relMSE against log seconds (about -1 for plain Monte
Carlo; steeper is better). Points up to --seed-spp average several seeds.
Strata are off (spp [1,1]): the sampler alone places the samples.
The method "adaptive" is adaptive sampling with the config's sampler: one
render per threshold, 0.1, 0.1/sqrt(2), 0.05 ... (min_spp 4 and max_spp
--max-spp, or the config's adaptive min_spp and max_spp when it sets them),
its seconds that render's render seconds, its spp the mean over the pixels.
Then the time to equal error: for each sampler and relMSE @TARGETS@, the render
seconds at which its rows reach it, read off the log-log line between the two
rows that bracket it (never extrapolated: "n/a" when no row gets that low,
"<=S" when its first row, at S seconds, is already below), and the speed-up
over the baseline, the first sampler: its seconds / the sampler's.

options:
  --reference FILE     the reference image (required; the render's size)
  --samplers A,B,...   samplers and "adaptive"; default @DEFAULTS@
                       (the first is the baseline)
  --max-seconds S      wall-time budget of the whole command (default 120),
                       from the process's start (as the kernel records it) to
                       its exit: start-up, loading the scene and the reference,
                       the accel, every sampler, seed and pass, the error
                       metrics, the tables and the CSVs (the passes end 0.1 s
                       early to leave those their time); not the --plot, drawn
                       after by a separate Python process. Each sampler in turn
                       gets an equal share of the time left; a pass starts only
                       if predicted to end inside it, and one still running at
                       its end is cancelled and dropped. Each sampler's first
                       pass (1 spp, one seed) runs whatever the budget, so each
                       has a row.
  --seeds N            seeds averaged at low spp (default 4)
  --seed-spp N         average seeds up to this spp (default 8)
  --max-spp N          stop doubling here (default 65536)
  --csv FILE           write the rows as CSV
  --equal-error-csv FILE  write the time-to-equal-error table as CSV (sampler,
                       target_relmse, seconds, status: reached | not-reached |
                       before-first-row, speedup_vs_baseline; empty cells where
                       not reached)
  --plot FILE.png      log-log plot of relMSE against seconds (matplotlib)
  --config FILE, --set KEY=JSON   the render config, as for tessera render
  -h, --help           this text
)";

std::string joined_numbers(std::span<const double> values, const char* sep) {
  std::string out;
  for (const double v : values) {
    if (!out.empty()) out += sep;
    out += format_g(v);
  }
  return out;
}

std::string help_text() {
  std::string h = kConvergeHelp;
  auto put = [&h](const std::string& key, const std::string& value) { h.replace(h.find(key), key.size(), value); };
  put("@TARGETS@", joined_numbers(kEqualErrorTargets, " and "));
  put("@DEFAULTS@", method_list(default_convergence_methods()));
  return h;
}

/// When this process started, on the study's clock, so that --max-seconds
/// covers its start-up too (`tessera` exec'd this executable: exec keeps the
/// process and its start time). /proc/self/stat's start time is in clock
/// ticks since boot, as CLOCK_BOOTTIME counts; without it, now.
StudyClock::time_point process_start() {
  const StudyClock::time_point now = StudyClock::now();
  std::ifstream f("/proc/self/stat");
  std::string stat;
  std::getline(f, stat);
  const size_t name_end = stat.rfind(')');  // the name in (…) may hold spaces
  if (name_end == std::string::npos) return now;
  std::istringstream fields(stat.substr(name_end + 1));
  std::string skip;
  for (int field = 3; field < 22; ++field) fields >> skip;
  unsigned long long start_ticks = 0;
  timespec boot{};
  if (!(fields >> start_ticks) || clock_gettime(CLOCK_BOOTTIME, &boot) != 0) return now;
  const double since = double(boot.tv_sec) + 1e-9 * double(boot.tv_nsec) - double(start_ticks) / double(sysconf(_SC_CLK_TCK));
  if (!(since > 0.0) || since > 3600.0) return now;  // an hour's start-up: the clocks disagree
  return now - std::chrono::duration_cast<StudyClock::duration>(std::chrono::duration<double>(since));
}

void print_row(const ConvergenceRow& r) {
  std::printf("%-16s %8llu %5d %10.3f %12.5g %12.5g %12s %12.5g\n", method_name(r.method).c_str(),
              (unsigned long long)r.spp, r.seeds, r.seconds, r.mse, r.relmse,
              r.est_relmse ? format_g(*r.est_relmse).c_str() : "n/a", r.efficiency());
  std::fflush(stdout);
}

void print_slopes(const std::vector<ConvergenceRow>& rows) {
  std::printf("\nfitted log relMSE = slope * log x + c (all points of each sampler; eps %g)\n", kRelMseEpsilon);
  std::printf("%-16s %16s %12s %8s\n", "sampler", "slope vs seconds", "slope vs spp", "points");
  for (const SamplerSlopes& s : convergence_slopes(rows))
    std::printf("%-16s %16.3f %12.3f %8zu\n", method_name(s.method).c_str(), s.vs_seconds.slope, s.vs_spp.slope,
                s.vs_seconds.points);
}

/// "3.21", "n/a" or "<=0.05", as the table prints a time to an error.
std::string time_cell(const TimeToError& t) {
  switch (t.crossing) {
    case Crossing::Reached: return format_g(t.seconds);
    case Crossing::BeforeFirst: return "<=" + format_g(t.seconds);
    case Crossing::NotReached: break;
  }
  return "n/a";
}

void print_equal_error(const std::vector<EqualErrorRow>& table) {
  if (table.empty()) return;
  std::printf("\ntime to equal error: render seconds to reach relMSE %s (log-log between the bracketing rows; "
              "speed-up = %s's seconds / the sampler's)\n",
              joined_numbers(kEqualErrorTargets, ", ").c_str(), method_name(table.front().method).c_str());
  std::printf("%-16s", "sampler");
  for (const double t : kEqualErrorTargets)
    std::printf(" %12s %9s", ("s to " + format_g(t)).c_str(), "speed-up");
  std::printf("\n");
  for (size_t i = 0; i < table.size(); i += std::size(kEqualErrorTargets)) {
    std::printf("%-16s", method_name(table[i].method).c_str());
    for (size_t k = 0; k < std::size(kEqualErrorTargets); ++k) {
      const EqualErrorRow& e = table[i + k];
      std::printf(" %12s %9s", time_cell(e.time).c_str(), e.speedup ? format_g(*e.speedup).c_str() : "n/a");
    }
    std::printf("\n");
  }
}

std::string rows_csv(const std::vector<ConvergenceRow>& rows) {
  std::ostringstream csv;
  csv << "sampler,spp,seeds,seconds,mse,relmse,est_relmse,efficiency\n";
  for (const ConvergenceRow& r : rows)
    csv << method_name(r.method) << ',' << r.spp << ',' << r.seeds << ',' << format_g(r.seconds) << ','
        << format_g(r.mse) << ',' << format_g(r.relmse) << ',' << (r.est_relmse ? format_g(*r.est_relmse) : "") << ','
        << format_g(r.efficiency()) << '\n';
  return csv.str();
}

std::string equal_error_csv(const std::vector<EqualErrorRow>& table) {
  std::ostringstream csv;
  csv << "sampler,target_relmse,seconds,status,speedup_vs_baseline\n";
  for (const EqualErrorRow& e : table)
    csv << method_name(e.method) << ',' << format_g(e.target) << ','
        << (e.time.reached() ? format_g(e.time.seconds) : "") << ',' << crossing_name(e.time.crossing) << ','
        << (e.speedup ? format_g(*e.speedup) : "") << '\n';
  return csv.str();
}

}  // namespace

int run_converge(int argc, char** argv) {
  const StudyClock::time_point start = process_start();
  std::string scene_path, reference_path, csv_path, equal_error_path, plot_path, config_path;
  std::vector<std::string> sets;
  ConvergenceOptions opt;
  double max_seconds = 120.0;
  std::string samplers = method_list(default_convergence_methods());
  for (ArgCursor args(argc, argv, "converge"); args.next();) {
    const std::string& a = args.arg();
    if (args.help()) {
      std::fputs(help_text().c_str(), stdout);
      return 0;
    } else if (a == "--reference") reference_path = args.value();
    else if (a == "--samplers") samplers = args.value();
    else if (a == "--max-seconds") max_seconds = parse_positive(args.value(), "--max-seconds");
    else if (a == "--seeds") opt.seeds = parse_int(args.value(), "--seeds", 1, 64);
    else if (a == "--seed-spp") opt.multi_seed_max_spp = uint64_t(parse_int(args.value(), "--seed-spp", 1, 1 << 24));
    else if (a == "--max-spp") opt.max_spp = uint64_t(parse_int(args.value(), "--max-spp", 1, 1 << 24));
    else if (a == "--csv") csv_path = args.value();
    else if (a == "--equal-error-csv") equal_error_path = args.value();
    else if (a == "--plot") plot_path = args.value();
    else if (a == "--config") config_path = args.value();
    else if (a == "--set") sets.push_back(args.value());
    else args.positional(scene_path);
  }
  if (scene_path.empty()) throw UsageError("missing the scene file (see tessera converge --help)");
  if (reference_path.empty()) throw UsageError("missing --reference REF.exr (see tessera converge --help)");
  for (const std::string& name : split_list(samplers, "--samplers")) {
    const auto m = parse_method(name);
    if (!m) throw UsageError("--samplers: unknown sampler '" + name + "'");
    opt.methods.push_back(*m);
  }
  // The passes end this much before the budget does, for what follows them:
  // the tables, the CSVs written and synced, the exit (0.02-0.05 s measured
  // on a loaded 2-core machine).
  constexpr double kOutputReserveSeconds = 0.1;
  opt.deadline = start + std::chrono::duration_cast<StudyClock::duration>(
                             std::chrono::duration<double>(std::max(0.0, max_seconds - kOutputReserveSeconds)));

  check_optional_output(csv_path, "--csv");
  if (!csv_path.empty() && csv_path == equal_error_path)
    throw UsageError("--equal-error-csv: the same file as --csv");
  check_optional_output(equal_error_path, "--equal-error-csv");
  check_optional_output(plot_path, "--plot");

  const RenderConfig cfg = load_config(config_path, sets);
  LoadOptions lo;
  lo.scene_index = cfg.scene_index;
  const Scene scene = load_gltf_file(scene_path, lo);
  const RgbImage reference = load_reference(reference_path, cfg.width, cfg.height, "--reference");

  std::printf("%-16s %8s %5s %10s %12s %12s %12s %12s\n", "sampler", "spp", "seeds", "seconds", "mse", "relmse",
              "est_relmse", "efficiency");
  ArenaPool pool;
  const std::vector<ConvergenceRow> rows = run_convergence(pool, scene, cfg, reference, opt, print_row);
  print_slopes(rows);
  const std::vector<EqualErrorRow> table = equal_error_table(rows, kEqualErrorTargets);
  print_equal_error(table);

  const std::string csv = rows_csv(rows);
  StagedOutputs out;
  if (!csv_path.empty()) out.stage_text(csv_path, csv);
  if (!equal_error_path.empty()) out.stage_text(equal_error_path, equal_error_csv(table));
  out.commit();
  for (const std::string& p : {csv_path, equal_error_path})
    if (!p.empty()) std::printf("wrote %s\n", p.c_str());
  if (!plot_path.empty())
    draw_plot("plot_convergence.py", csv, plot_path, {"--targets", joined_numbers(kEqualErrorTargets, ",")});
  return 0;
}

}  // namespace tessera::cli
