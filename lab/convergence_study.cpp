#include "lab/convergence_study.h"

#include "render/error_metrics.h"
#include "scheduler/render_session.h"

#include <cmath>
#include <map>
#include <memory>

namespace tessera {
namespace {

struct Point {
  uint64_t spp;
  double seconds, mse, relmse;
  std::optional<double> est;
};

double seconds_between(StudyClock::time_point a, StudyClock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// One seed's progressive render, a pass at a time: 1, 1, 2, 4 … samples per
/// pixel, up to `cap`.
struct SeedRun {
  RenderConfig cfg;
  uint64_t cap = 0;
  std::unique_ptr<RenderSession> session;  ///< made at the first pass, dropped when the seed stops
  std::vector<Point> points;
  double render_seconds = 0.0;  ///< cumulative
  bool alive = true;

  [[nodiscard]] uint64_t spp() const { return session ? session->samples_per_pixel() : 0; }
  [[nodiscard]] uint64_t next_count() const { return std::max<uint64_t>(1, spp()); }
  [[nodiscard]] bool next_within_cap() const { return spp() + next_count() <= cap; }
  void stop() {
    alive = false;
    session.reset();
  }
};

/// Renders the run's next pass and measures its error; a pass still running
/// at `end` is cancelled, and then the run stops and nothing is returned.
/// The accel and light table are `prepared`, built once for the whole study.
std::optional<PassCost> render_pass(ArenaPool& pool, const Scene& scene, const RgbImage& reference,
                                    const std::shared_ptr<const PreparedScene>& prepared, SeedRun& run,
                                    StudyClock::time_point end) {
  const auto t0 = StudyClock::now();
  if (!run.session) {
    run.session = std::make_unique<RenderSession>(pool, scene, run.cfg, nullptr, prepared);
    check_same_size(run.session->film(), reference, "reference");
  }
  const uint64_t count = run.next_count();
  CancelToken cancel;
  const ProgressFn at_end = [&](size_t, size_t) {
    if (StudyClock::now() >= end) cancel.cancel();
  };
  const auto t1 = StudyClock::now();
  const ScheduleResult sr = run.session->add_samples(count, at_end, &cancel);
  const auto t2 = StudyClock::now();
  if (sr.cancelled) {
    run.stop();
    return std::nullopt;
  }
  run.render_seconds += sr.seconds;
  const ReferenceError e = reference_error(run.session->film(), reference);
  run.points.push_back({run.session->samples_per_pixel(), run.render_seconds, e.mse, e.relmse,
                        estimated_relmse(run.session->film())});
  return PassCost{count, seconds_between(t1, t2), seconds_between(t0, t1) + seconds_between(t2, StudyClock::now())};
}

/// Whether two seeds' first images have the same error: the sampler ignores the seed.
bool same_error(const Point& a, const Point& b) { return a.relmse == b.relmse && a.mse == b.mse; }

/// Row `level` of a sampler: the mean over the seeds that got that far.
ConvergenceRow row_at(SamplerType s, const std::vector<SeedRun>& runs, size_t level) {
  ConvergenceRow row;
  row.sampler = s;
  row.spp = runs[0].points[level].spp;
  double est_sum = 0.0;
  int est_n = 0;
  for (const SeedRun& run : runs) {
    if (level >= run.points.size()) continue;
    const Point& p = run.points[level];
    ++row.seeds;
    row.seconds += p.seconds;
    row.mse += p.mse;
    row.relmse += p.relmse;
    if (p.est) {
      est_sum += *p.est;
      ++est_n;
    }
  }
  row.seconds /= row.seeds;
  row.mse /= row.seeds;
  row.relmse /= row.seeds;
  if (est_n) row.est_relmse = est_sum / est_n;
  return row;
}

/// One sampler's rows within its share, which ends at `end` (see the header).
std::vector<ConvergenceRow> sampler_rows(ArenaPool& pool, const Scene& scene, const RenderConfig& base,
                                         const RgbImage& reference, const ConvergenceOptions& opt, SamplerType s,
                                         const std::shared_ptr<const PreparedScene>& prepared,
                                         StudyClock::time_point end,
                                         const std::function<void(const ConvergenceRow&)>& on_row) {
  std::vector<SeedRun> runs(size_t(std::max(1, opt.seeds)));
  for (size_t k = 0; k < runs.size(); ++k) {
    runs[k].cfg = base;
    runs[k].cfg.sampler = s;
    runs[k].cfg.spp = {1, 1};
    runs[k].cfg.seed = base.seed + uint64_t(k);
    runs[k].cap = k == 0 ? opt.max_spp : std::min(opt.multi_seed_max_spp, opt.max_spp);
  }
  std::vector<ConvergenceRow> rows;
  std::optional<PassCost> last;
  for (size_t level = 0; runs[0].alive; ++level) {
    for (size_t k = 0; k < runs.size() && runs[0].alive; ++k) {
      SeedRun& run = runs[k];
      if (!run.alive) continue;
      const bool fits = !last || next_pass_fits(*last, run.next_count(), seconds_between(StudyClock::now(), end));
      if (!run.next_within_cap() || !fits) {
        run.stop();
        continue;
      }
      // The first pass runs to its end, whatever the share: a row per sampler.
      const auto cost = render_pass(pool, scene, reference, prepared, run, last ? end : StudyClock::time_point::max());
      if (!cost) continue;
      last = cost;
      if (level == 0 && k == 1 && same_error(runs[0].points[0], run.points[0]))
        for (size_t j = 1; j < runs.size(); ++j) {
          runs[j].stop();
          runs[j].points.clear();
        }
    }
    if (level >= runs[0].points.size()) break;
    rows.push_back(row_at(s, runs, level));
    if (on_row) on_row(rows.back());
  }
  return rows;
}

}  // namespace

std::string sampler_list(std::span<const SamplerType> samplers) {
  std::string out;
  for (const SamplerType s : samplers) {
    if (!out.empty()) out += ',';
    out += sampler_type_name(s);
  }
  return out;
}

double predicted_pass_seconds(const PassCost& last, uint64_t samples) {
  const double per_sample = last.samples ? last.render_seconds / double(last.samples) : last.render_seconds;
  return per_sample * double(samples) + last.fixed_seconds;
}

bool next_pass_fits(const PassCost& last, uint64_t samples, double seconds_left) {
  return predicted_pass_seconds(last, samples) <= seconds_left;
}

StudyClock::time_point share_end(StudyClock::time_point now, StudyClock::time_point deadline, size_t samplers_left) {
  if (deadline <= now || samplers_left == 0) return now;
  return now + (deadline - now) / samplers_left;
}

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

std::vector<EqualErrorRow> equal_error_table(const std::vector<ConvergenceRow>& rows, std::span<const double> targets) {
  std::vector<SamplerType> order;
  std::map<SamplerType, std::vector<ErrorAtTime>> curves;
  for (const ConvergenceRow& r : rows) {
    auto [it, added] = curves.try_emplace(r.sampler);
    if (added) order.push_back(r.sampler);
    it->second.push_back({r.seconds, r.relmse});
  }
  std::vector<EqualErrorRow> out;
  for (const SamplerType s : order)
    for (const double target : targets) {
      EqualErrorRow row{s, target, time_to_error(curves[s], target), std::nullopt};
      const std::optional<double> base = time_to_error(curves[order[0]], target).reached();
      if (base && row.time.reached()) row.speedup = *base / row.time.seconds;
      out.push_back(row);
    }
  return out;
}

std::vector<ConvergenceRow> run_convergence(ArenaPool& pool, const Scene& scene, const RenderConfig& base,
                                            const RgbImage& reference, const ConvergenceOptions& opt,
                                            const std::function<void(const ConvergenceRow&)>& on_row) {
  std::vector<ConvergenceRow> rows;
  const auto prepared = std::make_shared<const PreparedScene>(scene, base.tlas, base.accel);
  for (size_t i = 0; i < opt.samplers.size(); ++i) {
    const auto end = share_end(StudyClock::now(), opt.deadline, opt.samplers.size() - i);
    for (ConvergenceRow& r : sampler_rows(pool, scene, base, reference, opt, opt.samplers[i], prepared, end, on_row))
      rows.push_back(r);
  }
  return rows;
}

}  // namespace tessera
