#pragma once
/// The pass schedule and stopping rules of a progressive render, apart from
/// the rendering so they can be tested on made-up timings.
///
/// A round is one sample in each of the spp grid's X·Y pixel strata. Without
/// adaptive sampling every pixel takes the same samples: the first pass one
/// round (one sample when a time limit is set, so that a round too long for
/// the budget cannot overrun it), the second as many again, and every later
/// pass doubles the total (pbrt-v4's waves). With adaptive sampling each
/// pixel takes what adaptive_plan.h gives it. A pass may end inside a round:
/// the strata a partial round visits are spread over the pixel
/// (render/stratum_order.h). The film after N samples of a pixel is
/// bit-identical however they were split into passes.
///
/// Before each pass, in this order:
///   target_relmse  met (the true relMSE when a reference is given, else the
///                  estimate): stop. Otherwise the pass is cut to the samples
///                  a power law relMSE = a·N^−k through the last two passes (k = 1
///                  when they are under 10% apart)
///                  predicts the target needs (aiming at kTargetAim of it;
///                  from one pass, k = kMaxSlope, which cannot overshoot), so
///                  it stops near the target rather than up to 2× below;
///   max_spp        reached: stop (0 = 2^24; adaptive: its own max_spp too);
///   adaptive       every pixel converged: stop;
///   time_limit_s   the pass is cut to the samples the seconds per sample of
///                  the last pass predict fit in kTimeFill of the time left
///                  (cut passes give the remainder of a sample per pixel to
///                  pixels spread evenly over the image); less than
///                  kTimeLeftToStop of the limit left: stop. render_scene also starts no tile after
///                  the limit, so a render overruns by at most one tile.
/// The first pass always runs, so a render never returns an empty image.
#include "render/film.h"
#include "render/render_config.h"
#include "scheduler/adaptive_plan.h"

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace tessera {

inline constexpr double kTargetAim = 0.99;
inline constexpr double kMinSlope = 1.0, kMaxSlope = 2.0;
inline constexpr double kTimeFill = 0.95;
inline constexpr double kTimeLeftToStop = 0.05;

struct PassRecord {
  uint64_t spp = 0;      ///< samples per pixel after this pass (cumulative; adaptive: the most any pixel holds)
  double seconds = 0.0;  ///< render time from the first pass's start to this pass's end
  std::optional<double> est_relmse;  ///< empty below 2 samples per pixel
  std::optional<double> relmse;      ///< against the reference, if one was given
  uint64_t samples = 0;  ///< samples over all pixels after this pass (cumulative)
  size_t active = 0;     ///< pixels that took samples in this pass
};

enum class StopReason { Complete, TargetRelmse, TimeLimit, MaxSpp, Converged, Cancelled };
[[nodiscard]] std::string_view stop_reason_name(StopReason r);

/// The next pass: the same samples for every pixel, or counts per pixel
/// (adaptive sampling, or a uniform pass cut to a budget that is not a
/// whole number of samples per pixel).
struct PassPlan {
  uint64_t uniform = 0;      ///< every pixel takes this many (when per_pixel.counts is empty)
  AdaptivePass per_pixel;    ///< counts per pixel, when not empty
  uint64_t samples = 0;      ///< over all pixels; 0 = stop
  StopReason reason = StopReason::Complete;  ///< why it stops (when samples = 0)
  double predicted_seconds = 0.0;  ///< of this pass, from the last one's rate (0 for the first)
  [[nodiscard]] bool stop() const { return samples == 0; }
  [[nodiscard]] bool has_counts() const { return !per_pixel.counts.empty(); }
};

/// The next pass of a progressive render that has done `passes` into `film`.
[[nodiscard]] PassPlan next_progressive_pass(const RenderConfig& cfg, const std::vector<PassRecord>& passes,
                                             const Film& film);

/// Samples per pixel in one round (X·Y) and the cap on a pixel's samples.
[[nodiscard]] uint64_t samples_per_round(const RenderConfig& cfg);
[[nodiscard]] uint64_t max_samples_per_pixel(const RenderConfig& cfg);

/// The samples the budget rules (time_limit_s, target_relmse) allow in the
/// next pass, of `wanted`: wanted itself when neither cuts it.
[[nodiscard]] uint64_t budget_samples(const RenderConfig& cfg, const std::vector<PassRecord>& passes, uint64_t wanted,
                                      uint64_t pixels);

}  // namespace tessera
