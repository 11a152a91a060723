#include "tools/scale_ranks.h"

#include "tools/cli_common.h"
#include "core/input_error.h"
#include "io/exr_io.h"
#include "lab/number_format.h"
#include "scheduler/script_runner.h"
#include "scheduler/tile_order.h"

#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace tessera::cli {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split_words(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

/// Runs `argv`; throws with the end of its output when it fails.
void run_or_throw(const std::vector<std::string>& argv) {
  const ScriptResult r = run_process(argv);
  if (r.ok()) return;
  std::string cmd;
  for (const std::string& a : argv) {
    if (!cmd.empty()) cmd += ' ';
    cmd += a;
  }
  const std::string tail = r.output.size() > 2000 ? r.output.substr(r.output.size() - 2000) : r.output;
  throw std::runtime_error("scale --ranks: '" + cmd + "' failed (" +
                           (r.started ? "exit " + std::to_string(r.exit_code) : std::string("could not start")) +
                           "):\n" + tail);
}

fs::path tessera_executable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path("tessera") : self.parent_path() / "tessera";
}

std::vector<TileShape> tile_shapes(const RenderConfig& cfg) {
  std::vector<TileShape> out;
  for (const Tile& t : make_tiles(cfg.width, cfg.height, cfg.tile_size, cfg.tile_order))
    out.push_back({(t.x1 - t.x0) * (t.y1 - t.y0), t.y1 - t.y0});
  return out;
}

RankRun measure(const RankSweep& sweep, int ranks, int threads, const fs::path& dir) {
  std::vector<std::string> argv;
  for (std::string w : split_words(sweep.launcher)) {
    if (const size_t at = w.find("{ranks}"); at != std::string::npos) w.replace(at, 7, std::to_string(ranks));
    argv.push_back(w);
  }
  const fs::path exr = dir / ("ranks" + std::to_string(ranks) + ".exr");
  const fs::path stats = dir / ("ranks" + std::to_string(ranks) + ".json");
  for (const std::string& a : {tessera_executable().string(), std::string("render"), sweep.scene_path,
                               std::string("--mpi"), std::string("--quiet"), std::string("-o"), exr.string(),
                               std::string("--stats"), stats.string()})
    argv.push_back(a);
  if (!sweep.config_path.empty()) argv.insert(argv.end(), {"--config", sweep.config_path});
  for (const std::string& s : sweep.sets) argv.insert(argv.end(), {"--set", s});
  argv.insert(argv.end(), {"--set", "threads=" + std::to_string(threads)});
  run_or_throw(argv);

  std::ifstream in(stats);
  const nlohmann::json j = nlohmann::json::parse(in);
  RankRun r;
  r.ranks = ranks;
  r.seconds = j.at("render_seconds").get<double>();
  r.rank_tiles = j.at("rank_tiles").get<std::vector<uint64_t>>();
  r.bytes_sent = j.at("bytes_sent").get<uint64_t>();
  r.tiles_sent = j.value("tiles_sent", uint64_t(0));
  r.latency_s = j.value("link_latency_seconds", 0.0);
  r.bytes_per_s = j.value("link_bytes_per_second", 0.0);
  if (int(r.rank_tiles.size()) != ranks)
    throw std::runtime_error("scale --ranks: the render on " + std::to_string(ranks) + " ranks reports " +
                             std::to_string(r.rank_tiles.size()) + " ranks: is " + argv[0] + " an MPI launcher?");
  return r;
}

}  // namespace

RankStudy run_rank_sweep(const RankSweep& sweep, const RenderConfig& cfg, const ScalingRun& baseline,
                         double overhead_per_tile) {
  RankStudy s;
  s.threads = cfg.resolved_threads();
  const std::vector<TileShape> shapes = tile_shapes(cfg);
  if (shapes.size() != baseline.tile_costs.size())
    throw std::logic_error("scale --ranks: the tile layout differs from the baseline run's");
  const fs::path dir = fs::temp_directory_path() / ("tessera-scale-ranks-" + std::to_string(getpid()));
  fs::create_directories(dir);
  struct Cleanup {
    fs::path d;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(d, ec);
    }
  } cleanup{dir};

  std::optional<RgbImage> first;
  for (const int ranks : sweep.ranks) {
    std::fprintf(stderr, "scale: %d rank%s x %d thread%s under '%s'\n", ranks, ranks == 1 ? "" : "s", s.threads,
                 s.threads == 1 ? "" : "s", sweep.launcher.c_str());
    RankRun r = measure(sweep, ranks, s.threads, dir);
    const RgbImage img = read_image((dir / ("ranks" + std::to_string(ranks) + ".exr")).string());
    if (!first) first = img;
    r.identical = img.width == first->width && img.height == first->height && img.rgb == first->rgb;
    if (s.link.bytes_per_s == 0.0 && r.bytes_per_s > 0.0 && r.tiles_sent > 0) {
      // Bytes per pixel of the tiles that went out: those tiles' mean size is the layout's.
      const double mean_pixels = double(std::accumulate(shapes.begin(), shapes.end(), 0LL,
                                                        [](long long a, const TileShape& t) { return a + t.pixels; })) /
                                 double(shapes.size());
      s.link = {r.latency_s, r.bytes_per_s, double(r.bytes_sent) / (double(r.tiles_sent) * mean_pixels)};
    }
    s.runs.push_back(std::move(r));
  }
  const double cores = double(std::max(1u, std::thread::hardware_concurrency()));
  for (RankRun& r : s.runs) {
    const RankProjection p = project_ranks(baseline.tile_costs, shapes, r.ranks, s.threads, s.link, overhead_per_tile);
    r.predicted = p.seconds;
    r.predicted_adjusted = p.seconds * std::max(1.0, double(r.ranks * s.threads) / cores);
    if (r.bytes_per_s > 0.0 && r.seconds > 0.0)
      r.transfer_share = (double(r.bytes_sent) / r.bytes_per_s + 2.0 * double(r.tiles_sent) * r.latency_s) / r.seconds;
  }
  if (s.link.bytes_per_s > 0.0)
    for (const int t : sweep.projected_threads)
      for (const int ranks : sweep.projected_ranks)
        s.projection.push_back(project_ranks(baseline.tile_costs, shapes, ranks, t, s.link, overhead_per_tile));
  return s;
}

std::string rank_study_text(const RankStudy& s) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line,
                "\nacross MPI ranks (tessera render --mpi), %d thread%s per rank; model: rank 0's threads and the "
                "other ranks\nfrom one queue, each remote tile costing rank 0's MPI thread 2 x latency + its state / "
                "bandwidth:\n",
                s.threads, s.threads == 1 ? "" : "s");
  out += line;
  std::snprintf(line, sizeof line, "%6s %9s %9s %9s %7s %9s %7s  %s\n", "ranks", "seconds", "model", "model*", "err*",
                "MB sent", "xfer", "tiles per rank, image");
  out += line;
  for (const RankRun& r : s.runs) {
    std::string tiles;
    for (const uint64_t t : r.rank_tiles) {
      if (!tiles.empty()) tiles += ' ';
      tiles += std::to_string(t);
    }
    std::snprintf(line, sizeof line, "%6d %9.3f %9.3f %9.3f %+6.1f%% %9.2f %6.2f%%  [%s] %s\n", r.ranks, r.seconds,
                  r.predicted, r.predicted_adjusted, 100.0 * (r.predicted_adjusted / r.seconds - 1.0),
                  double(r.bytes_sent) * 1e-6, 100.0 * r.transfer_share, tiles.c_str(),
                  r.identical ? "identical" : "DIFFERS");
    out += line;
  }
  out += "(model*: stretched by ranks x threads / this machine's cores when that is more; xfer: the tiles' bytes "
         "over the measured bandwidth plus 2 latencies each, / seconds)\n";
  if (s.link.bytes_per_s <= 0.0) {
    out += "no projection: no run on two or more ranks measured the link\n";
    return out;
  }
  std::snprintf(line, sizeof line,
                "link: %.2f us latency, %.2f GB/s, %.1f bytes per tile pixel out and back; projection:\n",
                s.link.latency_s * 1e6, s.link.bytes_per_s * 1e-9, s.link.bytes_per_pixel);
  out += line;
  std::snprintf(line, sizeof line, "%6s %7s %10s %9s %9s %9s %9s %8s  %s\n", "ranks", "threads", "seconds", "speedup",
                "work", "gather", "tile", "gather%", "limit");
  out += line;
  for (const RankProjection& p : s.projection) {
    const double one = p.work_bound * double(p.ranks) * double(p.threads);
    std::snprintf(line, sizeof line, "%6d %7d %10.4f %9.1f %9.4f %9.4f %9.4f %7.1f%%  %s\n", p.ranks, p.threads,
                  p.seconds, one / p.seconds, p.work_bound, p.gather_bound, p.tile_bound, 100.0 * p.gather_busy,
                  p.limit().c_str());
    out += line;
  }
  return out;
}

std::string rank_study_csv_rows(const RankStudy& s, double one_thread_seconds) {
  std::ostringstream csv;
  for (const RankRun& r : s.runs) {
    const double speedup = one_thread_seconds / r.seconds;
    const auto [lo, hi] = std::minmax_element(r.rank_tiles.begin(), r.rank_tiles.end());
    csv << "measured-ranks," << r.ranks << ',' << s.threads << ',' << format_g(r.seconds) << ',' << format_g(speedup)
        << ',' << format_g(speedup / double(r.ranks * s.threads)) << ",," << *lo << ',' << *hi << ",,"
        << (r.identical ? "yes" : "no") << ",\n";
  }
  for (const RankProjection& p : s.projection) {
    const double one = p.work_bound * double(p.ranks) * double(p.threads);
    csv << "rank-model," << p.ranks << ',' << p.threads << ',' << format_g(p.seconds) << ',' << format_g(one / p.seconds)
        << ',' << format_g(one / (p.seconds * double(p.ranks * p.threads))) << ",,,,,,\n";
  }
  return csv.str();
}

}  // namespace tessera::cli
