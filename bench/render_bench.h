#pragma once
/// `tessera bench render`: the profiling setup (the config defaults:
/// cornell-bunny 500², 3×3 spp, depth 10; one thread) rendered once per
/// accel and sampler, runs interleaved, time ratios.
#include "accel/accel_info.h"
#include "render/render_config.h"
#include "sampling/sampler_type.h"
#include "scene/scene.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace tessera::bench {

struct RenderBenchOptions {
  std::vector<AccelType> accels{AccelType::Bvh2, AccelType::Bvh4, AccelType::Bvh8};
  std::vector<SamplerType> samplers;  ///< empty: the config's sampler
  int runs = 1;
  RenderConfig cfg;  ///< the profiling setup unless overridden (threads forced to 1 unless set)
};

[[nodiscard]] nlohmann::json run_render_bench(const std::string& scene_path, const Scene& scene,
                                              const RenderBenchOptions& opt);
[[nodiscard]] std::string render_table(const nlohmann::json& j);

}  // namespace tessera::bench
