#include "lab/schedule_sim.h"

#include <algorithm>
#include <functional>
#include <queue>
#include <stdexcept>
#include <utility>

namespace tessera {

SimulatedSchedule simulate_dynamic_queue(std::span<const double> costs, int threads, double overhead_per_tile) {
  if (threads < 1) throw std::invalid_argument("simulate_dynamic_queue: threads must be >= 1");
  SimulatedSchedule s;
  s.busy.assign(size_t(threads), 0.0);
  s.tiles.assign(size_t(threads), 0);
  // (time the thread becomes free, thread index): the earliest, then the lowest index.
  using Slot = std::pair<double, int>;
  std::priority_queue<Slot, std::vector<Slot>, std::greater<>> free_at;
  for (int t = 0; t < threads; ++t) free_at.push({0.0, t});
  for (const double c : costs) {
    const auto [t0, t] = free_at.top();
    free_at.pop();
    const double cost = c + overhead_per_tile;
    s.busy[size_t(t)] += cost;
    s.tiles[size_t(t)]++;
    s.total_work += cost;
    s.makespan = std::max(s.makespan, t0 + cost);
    free_at.push({t0 + cost, t});
  }
  return s;
}

SimulatedSchedule simulate_lpt(std::span<const double> costs, int threads, double overhead_per_tile) {
  std::vector<double> sorted(costs.begin(), costs.end());
  std::stable_sort(sorted.begin(), sorted.end(), std::greater<>());
  return simulate_dynamic_queue(sorted, threads, overhead_per_tile);
}

double makespan_lower_bound(std::span<const double> costs, int threads, double overhead_per_tile) {
  double total = 0.0, largest = 0.0;
  for (const double c : costs) {
    total += c + overhead_per_tile;
    largest = std::max(largest, c + overhead_per_tile);
  }
  return std::max(total / double(threads), largest);
}

}  // namespace tessera
