#pragma once
/// `tessera converge`: error against render time for several samplers, from
/// progressive renders at doubling samples per pixel (1, 2, 4, …) against a
/// reference image.
///  - Strata are off (spp [1, 1]) so the sampler alone places the samples:
///    the study compares samplers, not the jitter grid.
///  - At low spp the error of one image is itself noisy, so each point up to
///    `multi_seed_max_spp` is the mean over `seeds` seeds (seed, seed+1, …);
///    a sampler whose image does not depend on the seed (halton-none) gets one.
///  - Seconds are cumulative render seconds to reach that spp; the doubling
///    stops before a pass predicted to take the total past max_seconds.
#include "scheduler/arena_pool.h"
#include "core/image.h"
#include "render/render_config.h"
#include "scene/scene.h"

#include <functional>
#include <optional>
#include <vector>

namespace tessera {

struct ConvergenceOptions {
  std::vector<SamplerType> samplers;
  double max_seconds = 30.0;  ///< per sampler
  int seeds = 4;
  uint64_t multi_seed_max_spp = 8;
  uint64_t max_spp = 1 << 16;
};

struct ConvergenceRow {
  SamplerType sampler = SamplerType::Independent;
  uint64_t spp = 0;
  int seeds = 0;            ///< images averaged in this row
  double seconds = 0.0;     ///< mean cumulative render seconds
  double mse = 0.0;         ///< mean over the seeds
  double relmse = 0.0;      ///< mean over the seeds, ε = kRelMseEpsilon
  std::optional<double> est_relmse;  ///< the render's own estimate, mean over the seeds
  [[nodiscard]] double efficiency() const { return 1.0 / (relmse * seconds); }
};

/// Least-squares fit of log y = slope · log x + intercept.
struct LogLogFit {
  double slope = 0.0, intercept = 0.0;
  size_t points = 0;  ///< fewer than 2: no fit
};
[[nodiscard]] LogLogFit fit_log_log(const std::vector<double>& x, const std::vector<double>& y);

struct SamplerSlopes {
  SamplerType sampler;
  LogLogFit vs_seconds;  ///< log relMSE against log seconds (error against the time paid for it)
  LogLogFit vs_spp;      ///< log relMSE against log spp (free of timing noise)
};
[[nodiscard]] std::vector<SamplerSlopes> convergence_slopes(const std::vector<ConvergenceRow>& rows);

/// Runs the study; `on_row` sees each row as it is finished.
[[nodiscard]] std::vector<ConvergenceRow> run_convergence(ArenaPool& pool, const Scene& scene, const RenderConfig& base,
                                                          const RgbImage& reference, const ConvergenceOptions& opt,
                                                          const std::function<void(const ConvergenceRow&)>& on_row = {});

}  // namespace tessera
