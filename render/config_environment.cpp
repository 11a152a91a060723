#include "render/config_environment.h"

#include "io/environment_image.h"

namespace tessera {

std::optional<RgbImage> load_environment_map(const RenderConfig& cfg, const std::filesystem::path& scene_folder) {
  if (cfg.environment.kind != EnvironmentSpec::Kind::Image) return std::nullopt;
  const std::filesystem::path given(cfg.environment.image);
  const std::filesystem::path path = given.is_absolute() ? given : scene_folder / given;
  return read_environment_image(path.string(), "config.environment.image", {}, cfg.environment.image);
}

}  // namespace tessera
