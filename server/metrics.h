#pragma once
/// The server's counters, published at GET /metrics in Prometheus' text
/// format: requests by route and status, jobs by state, queue length, rays
/// traced and render seconds.
#include "scheduler/prepared_scene.h"

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace tessera::server {

enum class JobState;

/// The HTTP server's connection counters, passed in at exposition time.
struct ConnectionCounts {
  size_t open = 0;
  uint64_t refused = 0;
};

class Metrics {
 public:
  /// One answered request; `route` is the route's pattern, never the raw
  /// path, so hostile paths cannot grow the label set.
  void request(const std::string& route, int status);
  /// A job entered `to` (from `from`, or new when nullopt).
  void job_state(std::optional<JobState> from, JobState to);
  /// A request presented the token named `token_name`.
  void authorized(const std::string& token_name);
  /// A request that needed a token presented none or a wrong one.
  void unauthorized();
  /// A render finished (done or cancelled): its rays and tile-loop seconds.
  void render(uint64_t rays, double seconds);
  /// The MPI ranks the server renders on (1: this process alone).
  void set_ranks(int ranks);
  /// A render across ranks finished: the tiles each rank rendered (empty: rendered alone).
  void rank_tiles(const std::vector<uint64_t>& tiles);

  [[nodiscard]] uint64_t jobs_in(JobState s) const;
  /// The exposition text; the queue length and the prepared-scene cache's
  /// counters are the dispatcher's, passed in.
  [[nodiscard]] std::string prometheus_text(size_t queue_length, const PreparedSceneCache::Stats& cache = {},
                                            const ConnectionCounts& connections = {}) const;

 private:
  mutable std::mutex mu_;
  std::map<std::pair<std::string, int>, uint64_t> requests_;
  std::map<std::string, uint64_t> authorized_;  ///< by token name (the token file's few)
  uint64_t unauthorized_ = 0;
  double render_seconds_ = 0.0;
  uint64_t rays_ = 0;
  uint64_t renders_ = 0;
  std::vector<uint64_t> rank_tiles_ = std::vector<uint64_t>(1, 0);  ///< by rank: tiles rendered, all jobs
  std::array<std::atomic<int64_t>, 5> jobs_{};
};

}  // namespace tessera::server
