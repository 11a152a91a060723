#pragma once
/// A frame across MPI ranks (cluster/), simulated from one-process tile
/// costs, to project past the ranks at hand:
///  - one queue, tiles in order, each to whichever is free first: one of
///    rank 0's `threads` threads (the tile's cost), or another rank, which
///    renders the tile's rows on its `threads` threads (cost / min(threads,
///    rows)); ties go to rank 0's threads, then the lowest rank;
///  - every tile another rank renders costs rank 0's one MPI thread two
///    messages: 2 × latency + the tile's state, both ways, / bandwidth.
///    That thread is serial (rank 0's gather), and a tile is done when both
///    its render and its messages are, since with two tiles in flight a
///    rank's next tile arrives while it renders the one before.
/// The limit is named from three figures: the work over all threads (a
/// bound no schedule beats), rank 0's gather of an even share of the tiles
/// for the other ranks (what more ranks cannot get through faster), and the
/// largest tile on a rank's threads (tile granularity); or, when the
/// schedule ends well past them on one of rank 0's threads, the whole tiles
/// those threads render alone.
#include <cstddef>
#include <span>
#include <string>

namespace tessera {

struct TileShape {
  int pixels = 0;
  int rows = 0;
};

/// What a tile's state costs over the wire, measured (cluster/link_probe.h,
/// and the bytes a run sent per tile pixel).
struct LinkCost {
  double latency_s = 0.0;       ///< one message, one way
  double bytes_per_s = 0.0;     ///< one way
  double bytes_per_pixel = 0.0; ///< a tile's state, out and back together
  [[nodiscard]] double tile_seconds(const TileShape& t) const {
    return 2.0 * latency_s + (bytes_per_s > 0.0 ? double(t.pixels) * bytes_per_pixel / bytes_per_s : 0.0);
  }
};

struct RankProjection {
  int ranks = 0, threads = 0;
  double seconds = 0.0;       ///< simulated makespan
  double work_bound = 0.0;    ///< all tiles' cost / (ranks × threads)
  double gather_bound = 0.0;  ///< (ranks − 1) / ranks of all tiles' transfer time, on rank 0's one MPI thread
  double tile_bound = 0.0;    ///< the largest tile on another rank's threads
  double gather_busy = 0.0;   ///< simulated share of the makespan rank 0's MPI thread is busy
  size_t remote_tiles = 0;
  bool ends_on_rank0 = false;  ///< the last tile to finish is one of rank 0's threads'
  [[nodiscard]] double bound() const;
  /// "work", "gather" or "tile size": the largest figure; "rank 0 tiles" when
  /// the makespan is over 1.1 × that and ends on rank 0.
  [[nodiscard]] std::string limit() const;
};

/// `costs[i]`: tile i's seconds on one thread (one-process tile records, in
/// tile order); `shapes[i]` its size; `overhead_per_tile`: the queue's own cost.
[[nodiscard]] RankProjection project_ranks(std::span<const double> costs, std::span<const TileShape> shapes, int ranks,
                                           int threads, const LinkCost& link, double overhead_per_tile = 0.0);

}  // namespace tessera
