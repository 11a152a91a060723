#pragma once
/// The render config's `reference` image, read from inside the scene's
/// folder (io/reference_image.h says why only there).
#include "core/image.h"
#include "render/render_config.h"

#include <filesystem>
#include <optional>

namespace tessera {

/// The config's `reference` (if set) read from inside `scene_folder`.
[[nodiscard]] std::optional<RgbImage> load_config_reference(const RenderConfig& cfg,
                                                            const std::filesystem::path& scene_folder);

}  // namespace tessera
