#pragma once
/// The pass schedule and stopping rules of a progressive render, apart from
/// the rendering so they can be tested on made-up timings.
///
/// A round is one sample in each of the spp grid's X·Y pixel strata. Passes
/// have 1, 1, 2, 4, 8 … rounds (pbrt-v4's waves: with spp [1, 1] these are
/// 1, 1, 2, 4 … samples per pixel), so after pass k the film holds 2^k rounds
/// and always whole rounds: every stratum equally often, the estimate
/// unbiased. The film after N samples is bit-identical to one pass of N.
/// After each pass the rules are checked in this order:
///   target_relmse  the pass's estimated relMSE is at most the target;
///   max_spp        the next pass would pass the cap (whole rounds; 0 = 2^24);
///   time_limit_s   the next pass, predicted from the seconds per round of the
///                  pass just done, would end past the limit.
/// The first pass always runs, so a render never returns an empty image.
#include "render/render_config.h"

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace tessera {

struct PassRecord {
  uint64_t spp = 0;      ///< samples per pixel after this pass (cumulative)
  double seconds = 0.0;  ///< render time from the first pass's start to this pass's end
  std::optional<double> est_relmse;  ///< empty below 2 samples per pixel
  std::optional<double> relmse;      ///< against the reference, if one was given
};

enum class StopReason { Complete, TargetRelmse, TimeLimit, MaxSpp, Cancelled };
[[nodiscard]] std::string_view stop_reason_name(StopReason r);

struct PassDecision {
  uint64_t samples = 0;  ///< samples per pixel of the next pass; 0 = stop
  StopReason reason = StopReason::Complete;  ///< why it stops (when samples = 0)
  double predicted_seconds = 0.0;  ///< of the next pass (time rule only)
};

/// The next pass of a progressive render that has done `passes`.
[[nodiscard]] PassDecision next_progressive_pass(const RenderConfig& cfg, const std::vector<PassRecord>& passes);

/// Samples per pixel in one round (X·Y) and the cap in whole rounds.
[[nodiscard]] uint64_t samples_per_round(const RenderConfig& cfg);
[[nodiscard]] uint64_t max_rounds(const RenderConfig& cfg);

}  // namespace tessera
