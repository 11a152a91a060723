#pragma once
/// `tessera bench limit`: how far a render is from the cost of its rays
/// alone. Renders the scene on 1 thread, records every ray that render
/// traced (the same tiles and samples in the same order, through
/// PathIntegrator::record_tile), then traces exactly those rays alone on 1
/// thread: through Embree 3 (rtcIntersect1 for camera and bounce rays,
/// rtcOccluded1 for shadow rays) and through the render's own accel.
///   ratio           render seconds / Embree's seconds for its rays: what
///                   the render costs beyond the best traversal kernel
///   traversal_share the render's own accel on those rays / render seconds
///   rest_share      1 − traversal_share: shading, sampling, lights, film
#include "render/render_config.h"
#include "scene/scene.h"

#include <nlohmann/json.hpp>

#include <string>

namespace tessera::bench {

/// Throws std::runtime_error when Embree is not compiled in, InputError
/// naming the config key for a config it cannot replay (progressive or
/// adaptive passes, an image environment).
[[nodiscard]] nlohmann::json run_limit_bench(const std::string& scene_path, const Scene& scene, RenderConfig cfg);

[[nodiscard]] std::string limit_table(const nlohmann::json& j);

}  // namespace tessera::bench
