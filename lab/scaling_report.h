#pragma once
/// What `tessera scale` prints and writes for a scaling study
/// (scaling_study.h): the measured table with its model checks and the
/// projection, the tile-layout comparison, and both as CSV.
#include "lab/scaling_study.h"

#include <string>
#include <vector>

namespace tessera {

/// The measured runs, the queue overhead, the model checks and the projection.
[[nodiscard]] std::string scaling_report_text(const ScalingReport& rep, const RenderConfig& cfg);
/// One row per measured run and per projected count and model (the plot's input).
[[nodiscard]] std::string scaling_report_csv(const ScalingReport& rep);

/// The thread counts the tile-layout comparison projects to.
inline const std::vector<int> kLayoutProjectedThreads = {16, 64, 256};
[[nodiscard]] std::string tile_layouts_text(const std::vector<TileLayoutRun>& layouts, int threads);
[[nodiscard]] std::string tile_layouts_csv(const std::vector<TileLayoutRun>& layouts);

}  // namespace tessera
