#pragma once
/// `tessera converge`: error against render time for several samplers, from
/// progressive renders at doubling samples per pixel (1, 2, 4, …) against a
/// reference image.
///  - Strata are off (spp [1, 1]) so the sampler alone places the samples:
///    the study compares samplers, not the jitter grid.
///  - At low spp the error of one image is itself noisy, so each point up to
///    `multi_seed_max_spp` is the mean over `seeds` seeds (seed, seed+1, …);
///    a sampler whose image does not depend on the seed (halton-none) gets one.
///  - Seconds are cumulative render seconds to reach that spp.
///  - The study ends by `deadline` (wall clock). Each sampler in turn gets an
///    equal share of the time left, so one that stops early leaves its rest to
///    those after it. The seeds render pass by pass in turn (1 spp for each
///    seed, then 2, …); a pass starts only if it is predicted to end inside
///    the share (next_pass_fits), and a pass still running at the share's end
///    is cancelled and dropped, so a wrong prediction costs at most one tile.
///    A seed that misses a pass stops; the sampler stops when its first seed
///    does. The first seed's first pass always runs: every sampler has a row.
///  - Method `adaptive` (adaptive sampling with the config's sampler): each
///    point is a separate render, at thresholds 0.1, 0.1/√2, 0.05 … (error
///    about halved each), its seconds that render's render_seconds; the next
///    render starts only if predicted to fit (predicted_next_render_seconds).
#include "lab/equal_error.h"
#include "scheduler/arena_pool.h"
#include "core/image.h"
#include "render/render_config.h"
#include "scene/scene.h"

#include <array>
#include <chrono>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace tessera {

/// The samplers `tessera converge` compares when not told: all of them, plain
/// Monte Carlo (independent) first as the baseline of the time-to-equal-error
/// speed-ups, then the others in the sampler table's order.
inline constexpr std::array<SamplerType, std::size(kAllSamplerTypes)> kDefaultConvergeSamplers = [] {
  std::array<SamplerType, std::size(kAllSamplerTypes)> out{};
  size_t n = 0;
  out[n++] = SamplerType::Independent;
  for (const SamplerType s : kAllSamplerTypes)
    if (s != SamplerType::Independent) out[n++] = s;
  return out;
}();

/// "a,b,c": the names as --samplers takes them.
[[nodiscard]] std::string sampler_list(std::span<const SamplerType> samplers);

/// What one curve of rows is rendered with: one sampler at doubling spp, or
/// adaptive sampling (config key adaptive, the config's sampler) at falling
/// thresholds. Named as the CSV's sampler column names it: the sampler's
/// name, or "adaptive".
struct ConvergenceMethod {
  bool adaptive = false;
  SamplerType sampler = SamplerType::Independent;  ///< when not adaptive
  bool operator==(const ConvergenceMethod&) const = default;
};
inline constexpr std::string_view kAdaptiveMethodName = "adaptive";
[[nodiscard]] std::string method_name(const ConvergenceMethod& m);
[[nodiscard]] std::optional<ConvergenceMethod> parse_method(std::string_view name);

/// converge's methods when not told: kDefaultConvergeSamplers, then adaptive.
[[nodiscard]] std::vector<ConvergenceMethod> default_convergence_methods();
/// "a,b,adaptive", as --samplers takes them.
[[nodiscard]] std::string method_list(std::span<const ConvergenceMethod> methods);

/// The relMSE levels at which the time-to-equal-error table compares them.
inline constexpr double kEqualErrorTargets[] = {1e-2, 1e-3};

using StudyClock = std::chrono::steady_clock;

struct ConvergenceOptions {
  std::vector<ConvergenceMethod> methods;
  StudyClock::time_point deadline = StudyClock::time_point::max();  ///< the whole study ends by then
  int seeds = 4;
  uint64_t multi_seed_max_spp = 8;
  uint64_t max_spp = 1 << 16;
};

struct ConvergenceRow {
  ConvergenceMethod method;
  uint64_t spp = 0;  ///< adaptive: the mean over the pixels, rounded
  int seeds = 0;            ///< images averaged in this row
  double seconds = 0.0;     ///< mean cumulative render seconds; adaptive: the render's
  double mse = 0.0;         ///< mean over the seeds
  double relmse = 0.0;      ///< mean over the seeds, ε = kRelMseEpsilon
  std::optional<double> est_relmse;  ///< the render's own estimate, mean over the seeds
  [[nodiscard]] double efficiency() const { return 1.0 / (relmse * seconds); }
};

/// What one pass cost in wall seconds: the tile loop, and what does not grow
/// with the samples (the error metrics after it; at a seed's first pass, its
/// session's setup too).
struct PassCost {
  uint64_t samples = 0;  ///< per pixel
  double render_seconds = 0.0;
  double fixed_seconds = 0.0;
};

/// The wall seconds a pass of `samples` per pixel is predicted to take after
/// `last`: render time in proportion to the samples, the fixed part as long
/// as last time.
[[nodiscard]] double predicted_pass_seconds(const PassCost& last, uint64_t samples);

/// Whether that pass, started with `seconds_left` of the sampler's share,
/// is predicted to end inside it.
[[nodiscard]] bool next_pass_fits(const PassCost& last, uint64_t samples, double seconds_left);

/// The render seconds the next adaptive render is predicted to take, from
/// the earlier ones: the last times the last ratio between two (at least 1),
/// or twice the last when there is one (each threshold about halves the relMSE, and plain
/// Monte Carlo's time grows as 1/relMSE).
[[nodiscard]] double predicted_next_render_seconds(std::span<const double> render_seconds);

/// An equal share of what is left before `deadline` for each of `samplers_left`.
[[nodiscard]] StudyClock::time_point share_end(StudyClock::time_point now, StudyClock::time_point deadline,
                                               size_t samplers_left);

/// Least-squares fit of log y = slope · log x + intercept.
struct LogLogFit {
  double slope = 0.0, intercept = 0.0;
  size_t points = 0;  ///< fewer than 2: no fit
};
[[nodiscard]] LogLogFit fit_log_log(const std::vector<double>& x, const std::vector<double>& y);

struct SamplerSlopes {
  ConvergenceMethod method;
  LogLogFit vs_seconds;  ///< log relMSE against log seconds (error against the time paid for it)
  LogLogFit vs_spp;      ///< log relMSE against log spp (free of timing noise)
};
[[nodiscard]] std::vector<SamplerSlopes> convergence_slopes(const std::vector<ConvergenceRow>& rows);

/// One sampler's time to one relMSE level, read off its rows (time_to_error).
struct EqualErrorRow {
  ConvergenceMethod method;
  double target = 0.0;
  TimeToError time;
  /// The baseline's seconds / this sampler's (above 1: faster), when both reached it.
  std::optional<double> speedup;
};

/// For each sampler, in the order of `rows`, and each target: the baseline is
/// the first sampler.
[[nodiscard]] std::vector<EqualErrorRow> equal_error_table(const std::vector<ConvergenceRow>& rows,
                                                           std::span<const double> targets);

/// Runs the study; `on_row` sees each row as it is finished.
[[nodiscard]] std::vector<ConvergenceRow> run_convergence(ArenaPool& pool, const Scene& scene, const RenderConfig& base,
                                                          const RgbImage& reference, const ConvergenceOptions& opt,
                                                          const std::function<void(const ConvergenceRow&)>& on_row = {});

}  // namespace tessera
