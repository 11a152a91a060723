#include "lab/rank_model.h"

#include <algorithm>
#include <vector>

namespace tessera {

double RankProjection::bound() const { return std::max({work_bound, gather_bound, tile_bound}); }

std::string RankProjection::limit() const {
  if (ends_on_rank0 && seconds > 1.1 * bound()) return "rank 0 tiles";
  if (gather_bound >= work_bound && gather_bound >= tile_bound) return "gather";
  if (tile_bound >= work_bound) return "tile size";
  return "work";
}

RankProjection project_ranks(std::span<const double> costs, std::span<const TileShape> shapes, int ranks, int threads,
                             const LinkCost& link, double overhead_per_tile) {
  RankProjection p;
  p.ranks = std::max(1, ranks);
  p.threads = std::max(1, threads);
  const auto remote_cost = [&](size_t i) {
    return (costs[i] + overhead_per_tile) / double(std::min(p.threads, std::max(1, shapes[i].rows)));
  };
  std::vector<double> local(size_t(p.threads), 0.0), remote(size_t(p.ranks - 1), 0.0);
  double gather_free = 0.0, gather_busy = 0.0, work = 0.0, transfer = 0.0, largest = 0.0;
  for (size_t i = 0; i < costs.size(); ++i) {
    work += costs[i] + overhead_per_tile;
    transfer += link.tile_seconds(shapes[i]);
    largest = std::max(largest, remote.empty() ? costs[i] + overhead_per_tile : remote_cost(i));
    const auto l = std::min_element(local.begin(), local.end());
    const auto r = std::min_element(remote.begin(), remote.end());
    if (r == remote.end() || *l <= *r) {
      *l += costs[i] + overhead_per_tile;
      continue;
    }
    const double m = link.tile_seconds(shapes[i]);
    gather_free = std::max(gather_free, *r) + m;
    gather_busy += m;
    *r = std::max(*r + remote_cost(i), gather_free);
    p.remote_tiles++;
  }
  const double local_end = *std::max_element(local.begin(), local.end());
  const double remote_end = remote.empty() ? 0.0 : *std::max_element(remote.begin(), remote.end());
  p.seconds = std::max(local_end, remote_end);
  p.ends_on_rank0 = local_end >= remote_end;
  p.work_bound = work / (double(p.ranks) * double(p.threads));
  p.gather_bound = transfer * double(p.ranks - 1) / double(p.ranks);
  p.tile_bound = largest;
  p.gather_busy = p.seconds > 0.0 ? gather_busy / p.seconds : 0.0;
  return p;
}

}  // namespace tessera
