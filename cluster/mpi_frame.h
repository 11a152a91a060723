#pragma once
/// One frame rendered by every rank of MPI_COMM_WORLD, bit-identical to a
/// one-process render_scene() for any rank count, thread count, tile size
/// and tile order. Every rank has loaded the same scene (checked by
/// frame_hash.h first) and builds its own accel; rank 0 runs the pass loop
/// (plain, progressive and adaptive passes) and hands out the tiles
/// (distributed_pass.h), the others render them (tile_worker.h). Alone
/// (a singleton, size 1) it is render_scene() itself.
#include "cluster/cluster_stats.h"
#include "cluster/mpi_runtime.h"
#include "scheduler/render_scene.h"

#include <optional>
#include <stdexcept>

namespace tessera::cluster {

/// A frame that failed while other ranks held its tiles (or would not
/// stop): their state is unknown, and no later frame can count on them.
/// The message is the cause's.
struct RanksInDoubt : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct FrameResult {
  std::optional<RenderResult> render;  ///< rank 0 only
  ClusterStats cluster;                ///< rank 0 only
};

/// Collective over MPI_COMM_WORLD. `cb` as for render_scene(); only rank
/// 0's reference, progress and pass callbacks are used. A rank silent for
/// `rank_timeout_s` while it holds a tile fails the frame on rank 0
/// (std::runtime_error naming it). On rank 0 a failure while no other rank
/// holds a tile stops the others cleanly, ready for another frame, and
/// rethrows; one while they do throws RanksInDoubt. `probe_link`: time the
/// links first (link_probe.h), into the stats; every rank must pass the same.
[[nodiscard]] FrameResult render_frame(const MpiRuntime& mpi, ArenaPool& pool, const Scene& scene,
                                       const RenderConfig& cfg, const RenderCallbacks& cb, double rank_timeout_s,
                                       bool probe_link = false);

}  // namespace tessera::cluster
