#pragma once
/// `tessera serve --mpi`: rank 0 runs the service (HTTP, queue, job store)
/// and renders every job across all ranks, tiles handed out as for `render
/// --mpi`; the other ranks load each job's request as rank 0 did, from the
/// body the job database stores, and render the tiles they are given.
#include "cluster/mpi_runtime.h"
#include "server/frame_renderer.h"
#include "server/server_options.h"

namespace tessera::cli {

/// Rank 0's renderer: a job is sent to the other ranks, which must load the
/// same frame (the frame hash), then rendered across them. A rank that
/// cannot load it, or loads another frame, fails the job, named; a rank
/// silent past `rank_timeout_s`, or a frame that fails while other ranks
/// hold its tiles, ends every rank (MPI_Abort): the job database keeps the
/// accepted jobs for the next start.
[[nodiscard]] server::FrameRenderer render_across_ranks(const cluster::MpiRuntime& mpi, const server::ServerOptions& opt,
                                                        double rank_timeout_s);

/// Lets the other ranks go (after the last job); rank 0, once.
void release_ranks(const cluster::MpiRuntime& mpi);

/// A rank above 0: renders the jobs rank 0 sends until it lets the ranks go.
void serve_as_worker(const server::ServerOptions& opt);

}  // namespace tessera::cli
