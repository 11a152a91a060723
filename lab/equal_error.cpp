#include "lab/equal_error.h"

#include <cmath>
#include <vector>

namespace tessera {
namespace {

/// The log-log line through a and b, evaluated at relMSE `target`.
double log_log_seconds(const ErrorAtTime& a, const ErrorAtTime& b, double target) {
  const double la = std::log(a.relmse), lb = std::log(b.relmse);
  const double f = (std::log(target) - la) / (lb - la);
  return std::exp(std::log(a.seconds) + f * (std::log(b.seconds) - std::log(a.seconds)));
}

}  // namespace

TimeToError time_to_error(std::span<const ErrorAtTime> curve, double target) {
  std::vector<ErrorAtTime> pts;
  for (const ErrorAtTime& p : curve)
    if (p.seconds > 0.0 && p.relmse > 0.0) pts.push_back(p);
  for (size_t i = 0; i < pts.size(); ++i) {
    if (pts[i].relmse == target) return {Crossing::Reached, pts[i].seconds};
    if (pts[i].relmse > target) continue;
    if (i == 0) return {Crossing::BeforeFirst, pts[0].seconds};
    return {Crossing::Reached, log_log_seconds(pts[i - 1], pts[i], target)};
  }
  return {};
}

std::string_view crossing_name(Crossing c) {
  switch (c) {
    case Crossing::Reached: return "reached";
    case Crossing::BeforeFirst: return "before-first-row";
    case Crossing::NotReached: break;
  }
  return "not-reached";
}

}  // namespace tessera
