#pragma once
/// `tessera bench build`: accel build time per layout, on one thread and on
/// all cores (median of several builds), with node counts and memory.
#include "accel/accel_info.h"
#include "scene/scene.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace tessera::bench {

[[nodiscard]] nlohmann::json run_build_bench(const std::string& scene_path, const Scene& scene,
                                             const std::vector<AccelType>& accels, TlasMode tlas, int runs);
[[nodiscard]] std::string build_table(const nlohmann::json& j);

}  // namespace tessera::bench
