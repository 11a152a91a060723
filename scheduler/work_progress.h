#pragma once
/// How much of a render's planned work is done, 0…1, for progress bars. One
/// pass: its tiles done over its tiles. A progressive render against each
/// budget it has, the one nearest its end winning: time_limit_s (seconds
/// over the limit), max_spp (samples over the cap) and target_relmse
/// (samples over those predicted to reach the target: relMSE falls as 1/N,
/// so N · est/target are needed). Within a pass its samples count by the
/// fraction of its tiles done.
#include "render/render_config.h"
#include "scheduler/progressive_plan.h"

#include <cstdint>
#include <vector>

namespace tessera {

/// `passes`: the passes done; `pass_samples` and `pass_fraction`: the one
/// running (samples per pixel it adds, adaptive: on average; fraction of its tiles done);
/// `elapsed_seconds` since the first pass began. Never above 1.
[[nodiscard]] double planned_work_fraction(const RenderConfig& cfg, const std::vector<PassRecord>& passes,
                                           uint64_t pass_samples, double pass_fraction, double elapsed_seconds);

}  // namespace tessera
