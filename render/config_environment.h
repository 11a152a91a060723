#pragma once
/// The map of an image environment (config.environment.image) as the command
/// line reads it: a path relative to the scene file's folder, or absolute.
/// (The server confines it to the scene's folder or takes a data: URI:
/// server/render_request.cpp.)
#include "core/image.h"
#include "render/render_config.h"

#include <filesystem>
#include <optional>

namespace tessera {

/// The decoded map when the config's environment is an image, else nullopt.
/// InputError naming config.environment.image for a missing or bad file.
[[nodiscard]] std::optional<RgbImage> load_environment_map(const RenderConfig& cfg,
                                                           const std::filesystem::path& scene_folder);

}  // namespace tessera
