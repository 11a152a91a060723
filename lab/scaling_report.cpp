#include "lab/scaling_report.h"

#include "lab/number_format.h"
#include "scheduler/tile_order.h"

#include <cstdarg>
#include <cstdio>
#include <sstream>

namespace tessera {
namespace {

/// printf onto the end of `out`.
[[gnu::format(printf, 2, 3)]] void appendf(std::string& out, const char* fmt, ...) {
  va_list ap, ap2;
  va_start(ap, fmt);
  va_copy(ap2, ap);
  const int n = std::vsnprintf(nullptr, 0, fmt, ap);
  va_end(ap);
  if (n > 0) {
    const size_t at = out.size();
    out.resize(at + size_t(n) + 1);
    std::vsnprintf(out.data() + at, size_t(n) + 1, fmt, ap2);
    out.resize(at + size_t(n));
  }
  va_end(ap2);
}

/// "lo" or "lo-hi" (snprintf: GCC 12 warns falsely on the string concatenation).
std::string range_text(size_t lo, size_t hi) {
  char buf[48];
  if (lo == hi) std::snprintf(buf, sizeof buf, "%zu", lo);
  else std::snprintf(buf, sizeof buf, "%zu-%zu", lo, hi);
  return buf;
}

}  // namespace

std::string scaling_report_text(const ScalingReport& rep, const RenderConfig& cfg) {
  std::string out;
  appendf(out, "build %.4f s, once for every run (not in their seconds)\n", rep.build_seconds);
  appendf(out, "%8s %9s %9s %10s %9s %14s %10s %10s  %s\n", "threads", "seconds", "speed-up", "efficiency", "Mrays/s",
          "tiles/thread", "imbalance", "cores got", "image");
  for (size_t i = 0; i < rep.runs.size(); ++i) {
    const ScalingRun& r = rep.runs[i];
    const std::string tiles = range_text(r.tiles_min, r.tiles_max);
    appendf(out, "%8d %9.3f %9.3f %9.1f%% %9.2f %14s %10.3f %10.2f  %s\n", r.threads, r.seconds, r.speedup,
          100.0 * r.efficiency, r.mrays_per_second, tiles.c_str(), r.imbalance, r.cpu_cores,
          !r.difference.identical ? ("DIFFERS: " + r.difference.reason).c_str()
          : i == 0                ? "baseline"
                                  : "bit-identical");
  }
  appendf(out, "\nqueue overhead %.3g us per tile, start %.3g us (measured with empty tiles); %zu tiles of %d px, %s order\n",
              rep.overhead.per_tile * 1e6, rep.overhead.startup * 1e6, rep.tile_count, cfg.tile_size,
              std::string(tile_order_name(cfg.tile_order)).c_str());
  for (const ModelCheck& m : rep.checks) {
    appendf(out, "model check, %d threads: measured %.3f s with %.2f cores got; simulated %.3f s from the %d-thread "
                "tile costs (%+.1f%%), %.3f s from its own tile costs (%+.1f%%); its tiles cost %.3fx the CPU time\n",
                m.threads, m.measured, m.cores_got, m.predicted, rep.runs.front().threads, 100.0 * m.error(),
                m.predicted_own, 100.0 * m.error_own(), m.cost_ratio);
    if (m.predicted_adjusted() != m.predicted)
      appendf(out, "  with each thread on %.2f of a core (cores got / threads): simulated %.3f s (%+.1f%%)\n",
                  m.cores_got / m.threads, m.predicted_adjusted(), 100.0 * m.error_adjusted());
  }
  if (!rep.checks.empty() && rep.checks.front().cores_got < 0.9 * rep.checks.front().threads)
    appendf(out, "note: the runs got fewer cores than threads (other processes share this machine): wall-clock "
                "speed-ups here say little; the projection uses per-tile CPU time, which preemption does not inflate\n");
  appendf(out, "\nprojection from the %d-thread tile CPU costs (each thread on its own core, as fast as that run's):\n",
              rep.runs.front().threads);
  appendf(out, "%8s %10s %9s %9s %9s %9s %14s %10s\n", "threads", "queue s", "speed-up", "queue eff", "LPT eff",
          "bound eff", "tiles/thread", "imbalance");
  for (const ProjectionRow& p : rep.projection) {
    const std::string tiles = range_text(p.tiles_min, p.tiles_max);
    const double one = p.greedy_efficiency * p.threads * p.greedy_seconds;
    appendf(out, "%8d %10.3f %9.2f %8.1f%% %8.1f%% %8.1f%% %14s %10.3f\n", p.threads, p.greedy_seconds,
                one / p.greedy_seconds, 100.0 * p.greedy_efficiency, 100.0 * p.lpt_efficiency,
                100.0 * one / (p.threads * p.bound_seconds), tiles.c_str(), p.imbalance);
  }
  return out;
}

std::string scaling_report_csv(const ScalingReport& rep) {
  std::ostringstream csv;
  csv << "source,ranks,threads,seconds,speedup,efficiency,mrays_per_s,tiles_min,tiles_max,imbalance,identical,cpu_cores\n";
  for (const ScalingRun& r : rep.runs)
    csv << "measured,1," << r.threads << ',' << format_g(r.seconds) << ',' << format_g(r.speedup) << ',' << format_g(r.efficiency) << ','
        << format_g(r.mrays_per_second) << ',' << r.tiles_min << ',' << r.tiles_max << ',' << format_g(r.imbalance) << ','
        << (r.difference.identical ? "yes" : "no") << ',' << format_g(r.cpu_cores) << '\n';
  for (const ProjectionRow& p : rep.projection) {
    const double one = p.greedy_efficiency * p.threads * p.greedy_seconds;
    csv << "dynamic-queue,1," << p.threads << ',' << format_g(p.greedy_seconds) << ',' << format_g(one / p.greedy_seconds) << ','
        << format_g(p.greedy_efficiency) << ",," << p.tiles_min << ',' << p.tiles_max << ',' << format_g(p.imbalance) << ",,\n";
    csv << "lpt,1," << p.threads << ',' << format_g(p.lpt_seconds) << ',' << format_g(one / p.lpt_seconds) << ','
        << format_g(p.lpt_efficiency) << ",,,,,,\n";
    csv << "lower-bound,1," << p.threads << ',' << format_g(p.bound_seconds) << ',' << format_g(one / p.bound_seconds) << ','
        << format_g(one / (p.threads * p.bound_seconds)) << ",,,,,,\n";
  }
  return csv.str();
}

std::string tile_layouts_text(const std::vector<TileLayoutRun>& layouts, int threads) {
  std::string out;
  appendf(out, "\ntile layouts at %d threads; projected dynamic-queue efficiency from each layout's own tile costs,\n"
              "and [same costs]: the first order's costs replayed in this order (the order's effect alone):\n",
              threads);
  appendf(out, "%6s %10s %7s %9s %8s %8s %8s   %8s %8s %8s  %s\n", "tile", "order", "tiles", "seconds", "eff@16",
              "eff@64", "eff@256", "[@16", "@64", "@256]", "image");
  for (const TileLayoutRun& l : layouts) {
    appendf(out, "%6d %10s %7zu %9.3f", l.tile_size, std::string(tile_order_name(l.order)).c_str(), l.tiles, l.seconds);
    for (const ProjectionRow& p : l.projection) appendf(out, " %7.1f%%", 100.0 * p.greedy_efficiency);
    appendf(out, "  ");
    for (const ProjectionRow& p : l.projection_same_costs) appendf(out, " %7.1f%%", 100.0 * p.greedy_efficiency);
    appendf(out, "  %s\n", l.difference.identical ? "identical" : ("DIFFERS: " + l.difference.reason).c_str());
  }
  return out;
}

std::string tile_layouts_csv(const std::vector<TileLayoutRun>& layouts) {
  std::ostringstream lcsv;
  lcsv << "tile_size,order,threads,tiles,seconds,identical";
  for (const int t : kLayoutProjectedThreads) lcsv << ",efficiency_at_" << t;
  for (const int t : kLayoutProjectedThreads) lcsv << ",same_costs_efficiency_at_" << t;
  lcsv << '\n';
  for (const TileLayoutRun& l : layouts) {
    lcsv << l.tile_size << ',' << tile_order_name(l.order) << ',' << l.threads << ',' << l.tiles << ','
         << format_g(l.seconds) << ',' << (l.difference.identical ? "yes" : "no");
    for (const ProjectionRow& p : l.projection) lcsv << ',' << format_g(p.greedy_efficiency);
    for (const ProjectionRow& p : l.projection_same_costs) lcsv << ',' << format_g(p.greedy_efficiency);
    lcsv << '\n';
  }
  return lcsv.str();
}

}  // namespace tessera
