#pragma once
/// Rank 0's side of a frame across ranks: a PassRunner (scheduler/pass_runner.h)
/// whose tiles go to one queue in the configured order, drained at once by
/// rank 0's own render threads and by the other ranks, one tile per request,
/// so fast and slow ranks balance. The main thread serves the other ranks
/// while a second thread runs the local arena; only the main thread calls MPI.
#include "cluster/cluster_stats.h"
#include "cluster/mpi_runtime.h"
#include "cluster/mpi_wire.h"
#include "scheduler/pass_runner.h"

#include <chrono>
#include <cstdint>
#include <deque>
#include <vector>

namespace tessera::cluster {

class DistributedPasses {
 public:
  /// `rank_timeout_s`: a rank that holds a tile this long without a word
  /// (hung, stopped, or dead without MPI noticing) fails the frame, named.
  DistributedPasses(const MpiRuntime& mpi, ArenaPool& pool, const RenderConfig& cfg, double rank_timeout_s);

  /// One pass: every tile rendered on some rank, its state back in the film.
  /// Tiles of other ranks have thread −1 in the result's tile records; the
  /// counters include theirs.
  ScheduleResult run(RenderSession& session, const PassWork& work);
  /// After the last pass: tells every other rank the frame is done.
  void stop_workers();
  /// Whether some rank holds a tile rank 0 has not had back (after a
  /// failed pass: those ranks' state is unknown).
  [[nodiscard]] bool tiles_held() const;
  /// The per-rank figures so far (idle times set).
  [[nodiscard]] ClusterStats stats(int threads) const;

 private:
  const MpiRuntime& mpi_;
  ArenaPool& pool_;
  const RenderConfig& cfg_;
  std::deque<int> idle_;             ///< one entry per open request, oldest first
  std::vector<int> asked_;           ///< by rank: its requests in idle_
  std::vector<std::deque<uint32_t>> in_flight_;  ///< by rank: the tiles it holds, in the order sent
  using Clock = std::chrono::steady_clock;
  std::vector<Clock::time_point> heard_;  ///< by rank: its last message, or the tile sent to it while it held none
  double rank_timeout_s_;
  /// Throws naming the first rank that holds a tile past the timeout.
  void check_ranks_answer() const;
  SendQueue sends_;
  std::vector<uint32_t> counts_;     ///< this pass's samples per pixel, row-major
  ClusterStats stats_;
  double wall_seconds_ = 0.0;        ///< all passes so far
};

}  // namespace tessera::cluster
