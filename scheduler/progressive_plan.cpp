#include "scheduler/progressive_plan.h"

#include <algorithm>

namespace tessera {

std::string_view stop_reason_name(StopReason r) {
  switch (r) {
    case StopReason::Complete: return "complete";
    case StopReason::TargetRelmse: return "target_relmse";
    case StopReason::TimeLimit: return "time_limit";
    case StopReason::MaxSpp: return "max_spp";
    case StopReason::Cancelled: return "cancelled";
  }
  return "?";
}

uint64_t samples_per_round(const RenderConfig& cfg) { return uint64_t(cfg.samples_per_pixel()); }

uint64_t max_rounds(const RenderConfig& cfg) {
  const uint64_t cap = cfg.max_spp > 0 ? cfg.max_spp : (uint64_t(1) << 24);
  return std::max<uint64_t>(1, cap / samples_per_round(cfg));
}

PassDecision next_progressive_pass(const RenderConfig& cfg, const std::vector<PassRecord>& passes) {
  const uint64_t round = samples_per_round(cfg);
  if (passes.empty()) return {round, StopReason::Complete, 0.0};
  const PassRecord& last = passes.back();
  if (cfg.target_relmse > 0.0 && last.est_relmse && *last.est_relmse <= cfg.target_relmse)
    return {0, StopReason::TargetRelmse, 0.0};
  const uint64_t done_rounds = last.spp / round;
  const uint64_t cap = max_rounds(cfg);
  if (done_rounds >= cap) return {0, StopReason::MaxSpp, 0.0};
  const uint64_t next_rounds = std::min(done_rounds, cap - done_rounds);  // doubles the total
  PassDecision d{next_rounds * round, StopReason::Complete, 0.0};
  if (cfg.time_limit_s > 0.0) {
    const PassRecord* before = passes.size() >= 2 ? &passes[passes.size() - 2] : nullptr;
    const double last_seconds = last.seconds - (before ? before->seconds : 0.0);
    const uint64_t last_rounds = done_rounds - (before ? before->spp / round : 0);
    d.predicted_seconds = last_seconds / double(last_rounds) * double(next_rounds);
    if (last.seconds + d.predicted_seconds > cfg.time_limit_s) return {0, StopReason::TimeLimit, d.predicted_seconds};
  }
  return d;
}

}  // namespace tessera
