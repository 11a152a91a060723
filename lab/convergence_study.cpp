#include "lab/convergence_study.h"

#include "render/error_metrics.h"
#include "scheduler/render_scene.h"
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
  row.method = {false, s};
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

/// Adaptive sampling's rows within its share, which ends at `end`: one render
/// per threshold (see the header). The config's sampler, and its adaptive
/// min_spp and max_spp when it sets them.
std::vector<ConvergenceRow> adaptive_rows(ArenaPool& pool, const Scene& scene, const RenderConfig& base,
                                          const RgbImage& reference, const ConvergenceOptions& opt,
                                          const std::shared_ptr<const PreparedScene>& prepared,
                                          StudyClock::time_point end,
                                          const std::function<void(const ConvergenceRow&)>& on_row) {
  constexpr double kFirstThreshold = 0.1;
  constexpr uint64_t kMinSpp = 4;  // enough for a first variance estimate
  RenderConfig cfg = base;
  cfg.spp = {1, 1};
  cfg.time_limit_s = 0.0;
  cfg.target_relmse = 0.0;
  cfg.adaptive.min_spp = base.adaptive.enabled() ? base.adaptive.min_spp : std::min(kMinSpp, opt.max_spp);
  cfg.adaptive.max_spp = base.adaptive.enabled() ? base.adaptive.max_spp : std::max(cfg.adaptive.min_spp, opt.max_spp);
  std::vector<ConvergenceRow> rows;
  std::vector<double> seconds;
  double fixed_seconds = 0.0;  // what a render costs beyond its tile loops
  for (double t = kFirstThreshold;; t /= std::sqrt(2.0)) {
    const double left = seconds_between(StudyClock::now(), end);
    if (!seconds.empty() && predicted_next_render_seconds(seconds) + fixed_seconds > left) break;
    cfg.adaptive.threshold = t;
    CancelToken cancel;
    RenderCallbacks cb;
    cb.reference = &reference;
    cb.prepared = prepared;
    cb.prepared_reused = true;
    cb.cancel = &cancel;
    // The first render runs to its end, whatever the share: a row per method.
    if (!seconds.empty())
      cb.progress = [&](size_t, size_t) {
        if (StudyClock::now() >= end) cancel.cancel();
      };
    const auto t0 = StudyClock::now();
    const RenderResult r = render_scene(pool, scene, cfg, cb);
    if (cancel.is_cancelled()) break;
    seconds.push_back(r.stats.render_seconds);
    fixed_seconds = std::max(0.0, seconds_between(t0, StudyClock::now()) - r.stats.render_seconds);
    ConvergenceRow row;
    row.method = {true, base.sampler};
    row.spp = uint64_t(std::llround(r.stats.spp_mean));
    row.seeds = 1;
    row.seconds = r.stats.render_seconds;
    row.mse = r.stats.mse.value_or(0.0);
    row.relmse = r.stats.relmse.value_or(0.0);
    row.est_relmse = r.stats.est_relmse;
    rows.push_back(row);
    if (on_row) on_row(row);
    if (r.stats.spp_min >= cfg.adaptive.max_spp) break;  // every pixel at the cap: a lower threshold adds nothing
  }
  return rows;
}

}  // namespace

std::string method_name(const ConvergenceMethod& m) {
  return m.adaptive ? std::string(kAdaptiveMethodName) : std::string(sampler_type_name(m.sampler));
}

std::optional<ConvergenceMethod> parse_method(std::string_view name) {
  if (name == kAdaptiveMethodName) return ConvergenceMethod{true, SamplerType::Independent};
  if (const auto s = parse_sampler_type(name)) return ConvergenceMethod{false, *s};
  return std::nullopt;
}

std::vector<ConvergenceMethod> default_convergence_methods() {
  std::vector<ConvergenceMethod> out;
  for (const SamplerType s : kDefaultConvergeSamplers) out.push_back({false, s});
  out.push_back({true, SamplerType::Independent});
  return out;
}

std::string method_list(std::span<const ConvergenceMethod> methods) {
  std::string out;
  for (const ConvergenceMethod& m : methods) {
    if (!out.empty()) out += ',';
    out += method_name(m);
  }
  return out;
}

double predicted_next_render_seconds(std::span<const double> render_seconds) {
  const size_t n = render_seconds.size();
  if (n == 0) return 0.0;
  const double last = render_seconds[n - 1];
  if (n == 1 || !(render_seconds[n - 2] > 0.0)) return 2.0 * last;
  return last * std::max(1.0, last / render_seconds[n - 2]);  // a lower threshold never costs less
}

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
  std::map<std::string, size_t> index;
  std::vector<std::vector<double>> secs, spps, errs;
  for (const ConvergenceRow& r : rows) {
    auto [it, added] = index.try_emplace(method_name(r.method), out.size());
    if (added) {
      out.push_back({r.method, {}, {}});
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
  std::vector<ConvergenceMethod> order;
  std::map<std::string, std::vector<ErrorAtTime>> curves;
  for (const ConvergenceRow& r : rows) {
    auto [it, added] = curves.try_emplace(method_name(r.method));
    if (added) order.push_back(r.method);
    it->second.push_back({r.seconds, r.relmse});
  }
  std::vector<EqualErrorRow> out;
  for (const ConvergenceMethod& m : order)
    for (const double target : targets) {
      EqualErrorRow row{m, target, time_to_error(curves[method_name(m)], target), std::nullopt};
      const std::optional<double> base = time_to_error(curves[method_name(order[0])], target).reached();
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
  for (size_t i = 0; i < opt.methods.size(); ++i) {
    const auto end = share_end(StudyClock::now(), opt.deadline, opt.methods.size() - i);
    const ConvergenceMethod& m = opt.methods[i];
    for (ConvergenceRow& r : m.adaptive ? adaptive_rows(pool, scene, base, reference, opt, prepared, end, on_row)
                                        : sampler_rows(pool, scene, base, reference, opt, m.sampler, prepared, end, on_row))
      rows.push_back(r);
  }
  return rows;
}

}  // namespace tessera
