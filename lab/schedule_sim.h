#pragma once
/// Simulated schedules of recorded tile costs, to project thread scaling
/// past the cores at hand.
///  - dynamic queue: what TileScheduler does — tiles are taken in list order,
///    each by whichever thread becomes free first (greedy list scheduling);
///  - LPT: the same with the most expensive tiles first (Graham's longest
///    processing time rule, within 4/3 of the best possible makespan), the
///    bound a smarter tile order could reach.
/// Every tile costs its recorded seconds plus a fixed per-tile overhead (the
/// queue's own cost, measured). Ties go to the lowest thread index.
#include <cstddef>
#include <span>
#include <vector>

namespace tessera {

struct SimulatedSchedule {
  double makespan = 0.0;       ///< seconds until the last thread finishes
  std::vector<double> busy;    ///< per thread
  std::vector<size_t> tiles;   ///< per thread
  double total_work = 0.0;     ///< sum of tile costs, overhead included
  /// Parallel efficiency: total work / (threads × makespan), in (0, 1].
  [[nodiscard]] double efficiency() const {
    return makespan > 0.0 ? total_work / (double(busy.size()) * makespan) : 1.0;
  }
};

[[nodiscard]] SimulatedSchedule simulate_dynamic_queue(std::span<const double> costs, int threads,
                                                       double overhead_per_tile = 0.0);
[[nodiscard]] SimulatedSchedule simulate_lpt(std::span<const double> costs, int threads,
                                             double overhead_per_tile = 0.0);
/// No schedule can finish sooner: max(total / threads, largest tile).
[[nodiscard]] double makespan_lower_bound(std::span<const double> costs, int threads, double overhead_per_tile = 0.0);

}  // namespace tessera
