#pragma once
/// What moving a tile's state between rank 0 and another rank costs: the
/// latency of an empty message and the bandwidth of a large one, timed by
/// ping-pong before the frame (a few round trips per rank: milliseconds on
/// one machine or a fast network). The figures feed the scaling model's
/// transfer cost (lab/rank_model.h). Collective over MPI_COMM_WORLD.
#include "cluster/mpi_runtime.h"

namespace tessera::cluster {

struct LinkFigures {
  double latency_s = 0.0;        ///< one way, an empty message: the median over round trips, then over ranks
  double bytes_per_s = 0.0;      ///< one way, kProbeBytes messages, likewise
  static constexpr int kProbeBytes = 1 << 18;
};

/// Rank 0 gets the figures (zero with one rank); the others help and get zeros.
[[nodiscard]] LinkFigures probe_links(const MpiRuntime& mpi);

}  // namespace tessera::cluster
