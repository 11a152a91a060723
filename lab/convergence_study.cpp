#include "lab/convergence_study.h"

#include "render/error_metrics.h"
#include "scheduler/render_session.h"

#include <chrono>
#include <cmath>
#include <map>

namespace tessera {
namespace {

struct Point {
  uint64_t spp;
  double seconds, mse, relmse;
  std::optional<double> est;
};

/// One seed's progressive render: passes of 1, 1, 2, 4 … samples until the
/// next pass would pass `spp_cap` or (predicted) `max_seconds`. The scene's
/// accel and light table are `prepared`, built once for the whole study.
std::vector<Point> one_seed(ArenaPool& pool, const Scene& scene, const RenderConfig& cfg, const RgbImage& reference,
                            uint64_t spp_cap, double max_seconds, const std::shared_ptr<const PreparedScene>& prepared) {
  std::vector<Point> pts;
  RenderSession session(pool, scene, cfg, nullptr, prepared);
  check_same_size(session.film(), reference, "reference");
  double elapsed = 0.0, last_pass = 0.0;
  uint64_t last_count = 0;
  for (;;) {
    const uint64_t done = session.samples_per_pixel();
    const uint64_t count = std::max<uint64_t>(1, done);
    if (done + count > spp_cap) break;
    if (last_count && elapsed + last_pass / double(last_count) * double(count) > max_seconds) break;
    const ScheduleResult sr = session.add_samples(count);
    elapsed += sr.seconds;
    last_pass = sr.seconds;
    last_count = count;
    const ReferenceError e = reference_error(session.film(), reference);
    pts.push_back({session.samples_per_pixel(), elapsed, e.mse, e.relmse, estimated_relmse(session.film())});
  }
  return pts;
}

}  // namespace

LogLogFit fit_log_log(const std::vector<double>& x, const std::vector<double>& y) {
  LogLogFit f;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!(x[i] > 0.0) || !(y[i] > 0.0)) continue;
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
    ++f.points;
  }
  const double n = double(f.points);
  const double den = n * sxx - sx * sx;
  if (f.points < 2 || !(std::abs(den) > 0.0)) {
    f.points = std::min<size_t>(f.points, 1);
    return f;
  }
  f.slope = (n * sxy - sx * sy) / den;
  f.intercept = (sy - f.slope * sx) / n;
  return f;
}

std::vector<SamplerSlopes> convergence_slopes(const std::vector<ConvergenceRow>& rows) {
  std::vector<SamplerSlopes> out;
  std::map<SamplerType, size_t> index;
  std::vector<std::vector<double>> secs, spps, errs;
  for (const ConvergenceRow& r : rows) {
    auto [it, added] = index.try_emplace(r.sampler, out.size());
    if (added) {
      out.push_back({r.sampler, {}, {}});
      secs.emplace_back();
      spps.emplace_back();
      errs.emplace_back();
    }
    secs[it->second].push_back(r.seconds);
    spps[it->second].push_back(double(r.spp));
    errs[it->second].push_back(r.relmse);
  }
  for (size_t i = 0; i < out.size(); ++i) {
    out[i].vs_seconds = fit_log_log(secs[i], errs[i]);
    out[i].vs_spp = fit_log_log(spps[i], errs[i]);
  }
  return out;
}

std::vector<ConvergenceRow> run_convergence(ArenaPool& pool, const Scene& scene, const RenderConfig& base,
                                            const RgbImage& reference, const ConvergenceOptions& opt,
                                            const std::function<void(const ConvergenceRow&)>& on_row) {
  std::vector<ConvergenceRow> rows;
  const auto prepared = std::make_shared<const PreparedScene>(scene, base.tlas, base.accel);
  for (const SamplerType s : opt.samplers) {
    RenderConfig cfg = base;
    cfg.sampler = s;
    cfg.spp = {1, 1};
    std::vector<std::vector<Point>> runs;
    runs.push_back(one_seed(pool, scene, cfg, reference, opt.max_spp, opt.max_seconds, prepared));
    for (int k = 1; k < opt.seeds; ++k) {
      cfg.seed = base.seed + uint64_t(k);
      runs.push_back(one_seed(pool, scene, cfg, reference, std::min(opt.multi_seed_max_spp, opt.max_spp),
                              opt.max_seconds, prepared));
      // The same error at 1 spp under another seed: the image ignores the seed.
      if (k == 1 && !runs[0].empty() && !runs[1].empty() && runs[1][0].relmse == runs[0][0].relmse &&
          runs[1][0].mse == runs[0][0].mse) {
        runs.pop_back();
        break;
      }
    }
    for (size_t i = 0; i < runs[0].size(); ++i) {
      ConvergenceRow row;
      row.sampler = s;
      row.spp = runs[0][i].spp;
      double est_sum = 0.0;
      int est_n = 0;
      for (const auto& run : runs) {
        if (i >= run.size()) continue;
        ++row.seeds;
        row.seconds += run[i].seconds;
        row.mse += run[i].mse;
        row.relmse += run[i].relmse;
        if (run[i].est) {
          est_sum += *run[i].est;
          ++est_n;
        }
      }
      row.seconds /= row.seeds;
      row.mse /= row.seeds;
      row.relmse /= row.seeds;
      if (est_n) row.est_relmse = est_sum / est_n;
      rows.push_back(row);
      if (on_row) on_row(row);
    }
  }
  return rows;
}

}  // namespace tessera
