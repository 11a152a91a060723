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

namespace tessera::cluster {

struct FrameResult {
  std::optional<RenderResult> render;  ///< rank 0 only
  ClusterStats cluster;                ///< rank 0 only
};

/// Collective over MPI_COMM_WORLD. `cb` as for render_scene(); only rank
/// 0's reference, progress and pass callbacks are used. A rank silent for
/// `rank_timeout_s` while it holds a tile fails the frame on rank 0
/// (std::runtime_error naming it).
[[nodiscard]] FrameResult render_frame(const MpiRuntime& mpi, ArenaPool& pool, const Scene& scene,
                                       const RenderConfig& cfg, const RenderCallbacks& cb, double rank_timeout_s);

}  // namespace tessera::cluster
