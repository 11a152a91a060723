#pragma once
/// `tessera bench traverse`: one recorded ray set, every accel (and Embree
/// when built with it) timed on the same rays, single thread, median of
/// several interleaved runs; checks that all agree on hit/miss and closest t.
#include "accel/accel_info.h"
#include "bench/ray_set.h"
#include "render/render_config.h"
#include "scene/scene.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace tessera::bench {

struct TraverseOptions {
  RayKind kind = RayKind::Primary;
  size_t count = 250000;
  int runs = 5;
  std::vector<AccelType> accels{AccelType::Bvh2, AccelType::Bvh4, AccelType::Bvh8};
  std::vector<TlasMode> tlas{TlasMode::Auto};
  std::string embree = "auto";  ///< auto (flat below 20 M instanced triangles) | flat | instanced | off
  RenderConfig cfg;             ///< the render whose rays are recorded
  std::string save_rays;        ///< write the ray set here when not empty
  /// Also time bvh8 with Möller–Trumbore instead of the watertight test (not
  /// watertight; shows what watertightness costs).
  bool moller = false;
};

[[nodiscard]] bool embree_compiled_in();

/// Runs the benchmark; the JSON holds every figure the table shows.
[[nodiscard]] nlohmann::json run_traverse_bench(const std::string& scene_path, const Scene& scene,
                                                const TraverseOptions& opt);

[[nodiscard]] std::string traverse_table(const nlohmann::json& j);

}  // namespace tessera::bench
