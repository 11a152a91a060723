#pragma once
/// What a render across ranks reports beside RenderStats, merged into the
/// stats document by the front end. Busy and idle are thread-seconds: a
/// rank's `threads` render threads over the passes' wall time.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <vector>

namespace tessera::cluster {

struct ClusterStats {
  int ranks = 1;
  std::vector<uint64_t> rank_tiles;         ///< tiles each rank rendered, all passes
  std::vector<double> rank_busy_seconds;    ///< thread-seconds each rank spent rendering tiles
  std::vector<double> rank_idle_seconds;    ///< threads × the passes' wall time, less the busy time
  uint64_t bytes_sent = 0;                  ///< tile state over the wire, both ways
  uint64_t tiles_sent = 0;                  ///< tiles rendered on other ranks, all passes
  /// The link to the other ranks, timed before the frame (link_probe.h); 0: not measured.
  double link_latency_s = 0.0, link_bytes_per_s = 0.0;

  explicit ClusterStats(int rank_count = 1)
      : ranks(rank_count),
        rank_tiles(size_t(rank_count), 0),
        rank_busy_seconds(size_t(rank_count), 0.0),
        rank_idle_seconds(size_t(rank_count), 0.0) {}
  /// Sets the idle times from the busy ones: `threads` per rank over `wall_seconds`.
  void finish(int threads, double wall_seconds);
  [[nodiscard]] nlohmann::json to_json() const;
};

}  // namespace tessera::cluster
