#include "scheduler/work_progress.h"

#include <algorithm>

namespace tessera {

double planned_work_fraction(const RenderConfig& cfg, const std::vector<PassRecord>& passes, uint64_t pass_samples,
                             double pass_fraction, double elapsed_seconds) {
  pass_fraction = std::clamp(pass_fraction, 0.0, 1.0);
  if (!cfg.progressive()) return pass_fraction;
  const double samples = double(passes.empty() ? 0 : passes.back().spp) + pass_fraction * double(pass_samples);
  double f = samples / double(max_samples_per_pixel(cfg));
  if (cfg.adaptive.enabled() && !passes.empty()) {
    const double pixels = double(cfg.width) * double(cfg.height);
    f = std::max(f, 1.0 - double(passes.back().active) / pixels);  // pixels that have stopped
  }
  if (cfg.time_limit_s > 0.0) f = std::max(f, elapsed_seconds / cfg.time_limit_s);
  if (cfg.target_relmse > 0.0 && !passes.empty() && passes.back().est_relmse && *passes.back().est_relmse > 0.0) {
    const double needed = double(passes.back().spp) * *passes.back().est_relmse / cfg.target_relmse;
    f = std::max(f, samples / needed);
  }
  return std::clamp(f, 0.0, 1.0);
}

}  // namespace tessera
