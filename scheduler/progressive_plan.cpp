#include "scheduler/progressive_plan.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tessera {

std::string_view stop_reason_name(StopReason r) {
  switch (r) {
    case StopReason::Complete: return "complete";
    case StopReason::TargetRelmse: return "target_relmse";
    case StopReason::TimeLimit: return "time_limit";
    case StopReason::MaxSpp: return "max_spp";
    case StopReason::Converged: return "converged";
    case StopReason::Cancelled: return "cancelled";
  }
  return "?";
}

uint64_t samples_per_round(const RenderConfig& cfg) { return uint64_t(cfg.samples_per_pixel()); }

uint64_t max_samples_per_pixel(const RenderConfig& cfg) {
  uint64_t cap = cfg.max_spp > 0 ? cfg.max_spp : (uint64_t(1) << 24);
  if (cfg.adaptive.enabled()) cap = std::min(cap, cfg.adaptive.max_spp);
  return cap;
}

namespace {

/// The error the target rule reads: true with a reference, else estimated.
std::optional<double> target_metric(const PassRecord& p) { return p.relmse ? p.relmse : p.est_relmse; }

/// Total samples a relMSE of `goal` needs, from a power law e = a·N^−k
/// through the last two passes that have the metric (k clamped to
/// [kMinSlope, kMaxSlope]: QMC samplers fall faster than 1/N, and a
/// shallower fit of two noisy passes would send the pass past the target;
/// a reference's own noise flattens the fall only near its own relMSE).
/// From one pass k = kMaxSlope: the fastest fall, so that pass cannot go
/// past the target and the next has two points to fit.
double samples_for(const std::vector<PassRecord>& passes, double goal) {
  const PassRecord& last = passes.back();
  const double n1 = double(last.samples), e1 = *target_metric(last);
  double k = kMaxSlope;
  if (passes.size() >= 2 && target_metric(passes[passes.size() - 2])) {
    const PassRecord& prev = passes[passes.size() - 2];
    const double n0 = double(prev.samples), e0 = *target_metric(prev);
    // Passes less than 10% apart give no usable slope: the Monte Carlo rate, 1/N.
    if (n1 < 1.1 * n0) k = 1.0;
    else if (e0 > 0.0 && e1 > 0.0) k = std::clamp(std::log(e0 / e1) / std::log(n1 / n0), kMinSlope, kMaxSlope);
  }
  return n1 * std::pow(e1 / goal, 1.0 / k);
}

/// Seconds per sample of the last pass (its wall time over its samples,
/// over all pixels), if it took any.
std::optional<double> seconds_per_sample(const std::vector<PassRecord>& passes) {
  const PassRecord* before = passes.size() >= 2 ? &passes[passes.size() - 2] : nullptr;
  const double seconds = passes.back().seconds - (before ? before->seconds : 0.0);
  const uint64_t samples = passes.back().samples - (before ? before->samples : 0);
  if (samples == 0 || !(seconds > 0.0)) return std::nullopt;
  return seconds / double(samples);
}

/// `samples` spread over the pixels: each takes samples / pixels, and the
/// remainder goes one each to the pixels whose golden-ratio sequence value
/// frac(i·φ) is lowest (spread evenly over the image: no band or block left
/// behind).
AdaptivePass spread_samples(uint64_t samples, uint64_t pixels) {
  constexpr double kGolden = 0.6180339887498949;
  const uint64_t each = samples / pixels;
  const size_t extra = size_t(samples - each * pixels);
  std::vector<uint32_t> rank(static_cast<size_t>(pixels));
  std::iota(rank.begin(), rank.end(), 0u);
  const auto u = [&](uint32_t i) { return double(i) * kGolden - std::floor(double(i) * kGolden); };
  std::nth_element(rank.begin(), rank.begin() + std::ptrdiff_t(extra), rank.end(),
                   [&](uint32_t a, uint32_t b) { return u(a) < u(b); });
  AdaptivePass p;
  p.counts.assign(size_t(pixels), uint32_t(each));
  for (size_t k = 0; k < extra; ++k) ++p.counts[rank[k]];
  p.samples = samples;
  p.active = each > 0 ? size_t(pixels) : extra;
  return p;
}

}  // namespace

uint64_t budget_samples(const RenderConfig& cfg, const std::vector<PassRecord>& passes, uint64_t wanted,
                        uint64_t pixels) {
  if (passes.empty()) return wanted;
  const PassRecord& last = passes.back();
  if (cfg.target_relmse > 0.0 && target_metric(last)) {
    const double needed = samples_for(passes, kTargetAim * cfg.target_relmse) - double(last.samples);
    // At least an eighth of a sample per pixel (spread over the image): a
    // smaller pass moves the error by less than the fit can tell, while a
    // whole sample per pixel overshoots a target that lies within a few
    // samples (one sample is 11% of a 9-spp render).
    const double allowed = std::max(needed, double(pixels) / 8.0);
    if (allowed < double(wanted)) wanted = uint64_t(std::ceil(allowed));
  }
  if (cfg.time_limit_s > 0.0) {
    const double left = cfg.time_limit_s - last.seconds;
    if (left < kTimeLeftToStop * cfg.time_limit_s) return 0;
    if (const std::optional<double> rate = seconds_per_sample(passes)) {
      const double fits = std::floor(kTimeFill * left / *rate);
      if (fits < double(wanted)) wanted = uint64_t(std::max(0.0, fits));
    }
  }
  return wanted;
}

PassPlan next_progressive_pass(const RenderConfig& cfg, const std::vector<PassRecord>& passes, const Film& film) {
  const uint64_t round = samples_per_round(cfg);
  const uint64_t cap = max_samples_per_pixel(cfg);
  const uint64_t pixels = uint64_t(film.width()) * uint64_t(film.height());
  PassPlan plan;
  if (!passes.empty()) {
    const std::optional<double> m = target_metric(passes.back());
    if (cfg.target_relmse > 0.0 && m && *m <= cfg.target_relmse) {
      plan.reason = StopReason::TargetRelmse;
      return plan;
    }
  }
  uint64_t wanted = 0;
  if (cfg.adaptive.enabled()) {
    plan.per_pixel = plan_adaptive_pass(film, cfg.adaptive, round, cap);
    // Under a time limit the first pass is one sample per pixel here too: min_spp may not fit.
    if (passes.empty() && cfg.time_limit_s > 0.0) shrink_pass(plan.per_pixel, pixels);
    wanted = plan.per_pixel.samples;
    if (wanted == 0) {
      plan.reason = plan.per_pixel.converged > 0 ? StopReason::Converged : StopReason::MaxSpp;
      return plan;
    }
  } else {
    const uint64_t done = passes.empty() ? 0 : passes.back().spp;
    if (done >= cap) {
      plan.reason = StopReason::MaxSpp;
      return plan;
    }
    const uint64_t first = cfg.time_limit_s > 0.0 ? 1 : round;
    plan.uniform = std::min(passes.empty() ? first : done, cap - done);
    wanted = plan.uniform * pixels;
  }
  const uint64_t allowed = budget_samples(cfg, passes, wanted, pixels);
  if (allowed < wanted) {
    if (plan.has_counts()) {
      shrink_pass(plan.per_pixel, allowed);
    } else {
      plan.uniform = allowed / pixels;
      if (allowed % pixels) plan.per_pixel = spread_samples(allowed, pixels);
    }
  }
  plan.samples = plan.has_counts() ? plan.per_pixel.samples : plan.uniform * pixels;
  if (plan.samples == 0) {
    plan.reason = StopReason::TimeLimit;
    return plan;
  }
  if (!passes.empty() && cfg.time_limit_s > 0.0)
    if (const std::optional<double> rate = seconds_per_sample(passes)) plan.predicted_seconds = *rate * double(plan.samples);
  return plan;
}

}  // namespace tessera
