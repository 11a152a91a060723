#pragma once
/// `tessera scale --ranks`: the same frame rendered by `tessera render --mpi`
/// under an MPI launcher at each rank count (the launcher is run once per
/// count, since one mpirun job has one size), checked bit-identical to the
/// first, against the rank model (lab/rank_model.h) fed with this process's
/// one-thread tile costs and the link the runs measured, then projected to
/// more ranks.
#include "lab/rank_model.h"
#include "lab/scaling_study.h"
#include "render/render_config.h"

#include <cstdint>
#include <string>
#include <vector>

namespace tessera::cli {

struct RankSweep {
  std::string scene_path, config_path;
  std::vector<std::string> sets;
  std::vector<int> ranks;            ///< measured
  std::vector<int> projected_ranks;  ///< modelled
  std::vector<int> projected_threads;
  /// The launcher, "{ranks}" replaced by the rank count; split on spaces.
  std::string launcher = "mpirun --bind-to none --oversubscribe -np {ranks}";
};

struct RankRun {
  int ranks = 0;
  double seconds = 0.0;  ///< render_seconds
  std::vector<uint64_t> rank_tiles;
  uint64_t bytes_sent = 0, tiles_sent = 0;
  double latency_s = 0.0, bytes_per_s = 0.0;
  bool identical = true;  ///< to the first count's image
  double predicted = 0.0;           ///< the model for this many ranks, one core per thread
  double predicted_adjusted = 0.0;  ///< stretched by ranks × threads / cores when oversubscribed
  double transfer_share = 0.0;      ///< the tiles' transfer time by the link figures / seconds
};

struct RankStudy {
  int threads = 1;  ///< per rank
  std::vector<RankRun> runs;
  LinkCost link;    ///< from the first run on more than one rank; zero without one
  std::vector<RankProjection> projection;
};

/// Runs the sweep; `baseline` gives the tile costs (seconds on one thread, in tile order).
[[nodiscard]] RankStudy run_rank_sweep(const RankSweep& sweep, const RenderConfig& cfg, const ScalingRun& baseline,
                                       double overhead_per_tile);

[[nodiscard]] std::string rank_study_text(const RankStudy& s);
/// Rows for scaling_report_csv's columns ("measured-ranks", "rank-model").
[[nodiscard]] std::string rank_study_csv_rows(const RankStudy& s, double one_thread_seconds);

}  // namespace tessera::cli
