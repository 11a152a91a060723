#include "cluster/cluster_stats.h"

#include <algorithm>

namespace tessera::cluster {

void ClusterStats::finish(int threads, double wall_seconds) {
  for (size_t r = 0; r < rank_busy_seconds.size(); ++r)
    rank_idle_seconds[r] = std::max(0.0, double(threads) * wall_seconds - rank_busy_seconds[r]);
}

nlohmann::json ClusterStats::to_json() const {
  nlohmann::json j = {{"ranks", ranks},
                      {"rank_tiles", rank_tiles},
                      {"rank_busy_seconds", rank_busy_seconds},
                      {"rank_idle_seconds", rank_idle_seconds},
                      {"bytes_sent", bytes_sent},
                      {"tiles_sent", tiles_sent}};
  if (link_bytes_per_s > 0.0) {
    j["link_latency_seconds"] = link_latency_s;
    j["link_bytes_per_second"] = link_bytes_per_s;
  }
  return j;
}

}  // namespace tessera::cluster
