#pragma once
/// Ray sets for the traversal benchmark, recorded from the real workload:
/// the path tracer renders the scene under the given config and keeps the
/// rays of one kind (camera rays; bounce rays, i.e. depth >= 1; shadow rays).
#include "render/ray_recorder.h"
#include "render/render_config.h"
#include "scene/scene.h"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tessera::bench {

enum class RayKind { Primary, Bounce, Shadow };

[[nodiscard]] std::string_view ray_kind_name(RayKind k);
[[nodiscard]] std::optional<RayKind> parse_ray_kind(std::string_view s);

/// Renders whole-image passes of one sample per pixel (sample index 0, 1, …)
/// until at least `count` rays of `kind` were traced, then keeps `count` of
/// them evenly spread over the passes, in trace order (camera rays stay in
/// pixel order, so they stay coherent).
[[nodiscard]] std::vector<RecordedRay> record_rays(const Scene& scene, const RenderConfig& cfg, RayKind kind,
                                                   size_t count);

/// Raw little-endian floats, 7 per ray (origin, direction, tmax).
void save_rays(const std::string& path, const std::vector<RecordedRay>& rays);

}  // namespace tessera::bench
