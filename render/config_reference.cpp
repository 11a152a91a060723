#include "render/config_reference.h"

#include "io/reference_image.h"

namespace tessera {
namespace fs = std::filesystem;

std::optional<RgbImage> load_config_reference(const RenderConfig& cfg, const fs::path& scene_folder) {
  if (cfg.reference.empty()) return std::nullopt;
  const fs::path p = resolve_inside_folder(scene_folder, cfg.reference, "config.reference");
  return load_reference(p, cfg.width, cfg.height, "config.reference", cfg.reference);
}

}  // namespace tessera
