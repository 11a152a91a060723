#pragma once
/// Time to equal error: the seconds at which a curve of relMSE against time,
/// measured at a few points, reaches a target relMSE. `tessera converge`
/// reads its rows this way and `tessera_peer_bench` its ladder, so a method
/// is judged by the same rule wherever it is compared.
#include <optional>
#include <span>
#include <string_view>

namespace tessera {

/// One measured point: an image's relMSE and the seconds it cost.
struct ErrorAtTime {
  double seconds = 0.0;
  double relmse = 0.0;
};

enum class Crossing {
  Reached,         ///< between two points, or exactly on one
  BeforeFirst,     ///< the first point is already below the target: sooner than it, by how much is unknown
  NotReached,      ///< no point gets down to the target
};

struct TimeToError {
  Crossing crossing = Crossing::NotReached;
  /// Reached: the time. BeforeFirst: the first point's seconds (an upper bound). NotReached: 0.
  double seconds = 0.0;
  /// The time, only when it was read off the curve.
  [[nodiscard]] std::optional<double> reached() const {
    return crossing == Crossing::Reached ? std::optional<double>(seconds) : std::nullopt;
  }
};

/// Where `curve` (points in the order measured) first gets down to `target`:
/// a point exactly at the target gives its own seconds; otherwise the first
/// neighbours a (above the target) and b (below it) give the straight line
/// through them in log relMSE against log seconds,
///   log t = log t_a + (log target − log e_a) · (log t_b − log t_a) / (log e_b − log e_a).
/// Never extrapolated past the points. Points without positive seconds and
/// relMSE (no logarithm) are skipped.
[[nodiscard]] TimeToError time_to_error(std::span<const ErrorAtTime> curve, double target);

/// "reached", "before-first-row" or "not-reached", as the CSVs write it.
[[nodiscard]] std::string_view crossing_name(Crossing c);

}  // namespace tessera
