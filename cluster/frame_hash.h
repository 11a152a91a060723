#pragma once
/// What must be the same on every rank for their tiles to make one image:
/// the scene as each rank loaded it (its file's bytes, and its geometry,
/// instances and decoded textures, which come from buffers and images the
/// file only names), the environment map, the effective config and the
/// build. Rank 0 gathers every rank's hash before any tile is rendered.
#include "cluster/mpi_runtime.h"
#include "core/image.h"
#include "lights/environment_light.h"
#include "scene/scene.h"

#include <cstdint>
#include <string>

namespace tessera::cluster {

/// FNV-1a 64 over the scene file's bytes, the loaded scene's arrays, the
/// environment map (null: none), `config_json` and the build id.
[[nodiscard]] uint64_t frame_hash(const std::string& scene_bytes, const Scene& scene, const RgbImage* environment_map,
                                  const std::string& config_json);
/// The same with an image environment's light as the server prepares it
/// (its texels, strength applied; null or uniform: none).
[[nodiscard]] uint64_t frame_hash(const std::string& scene_bytes, const Scene& scene,
                                  const EnvironmentLight* environment, const std::string& config_json);

/// Collective: the lowest rank whose hash differs from rank 0's, or −1 when
/// all agree; every rank gets the same answer. Rank 0 prints the mismatch.
[[nodiscard]] int first_mismatching_rank(const MpiRuntime& mpi, uint64_t hash);

}  // namespace tessera::cluster
