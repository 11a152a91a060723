#pragma once
/// What must be the same on every rank for their tiles to make one image:
/// the scene file's bytes, the effective config and the build. Rank 0
/// gathers every rank's hash before any tile is rendered.
#include "cluster/mpi_runtime.h"

#include <cstdint>
#include <string>

namespace tessera::cluster {

/// FNV-1a 64 over the scene file's bytes, `config_json` and the build id.
[[nodiscard]] uint64_t frame_hash(const std::string& scene_bytes, const std::string& config_json);

/// Collective: the lowest rank whose hash differs from rank 0's, or −1 when
/// all agree; every rank gets the same answer. Rank 0 prints the mismatch.
[[nodiscard]] int first_mismatching_rank(const MpiRuntime& mpi, uint64_t hash);

}  // namespace tessera::cluster
