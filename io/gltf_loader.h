#pragma once
/// glTF 2.0 (.gltf with external or data: buffers, and .glb) into a Scene.
/// File access is confined: a scene loaded from disk may read only files
/// inside its own folder; a scene given in memory may read no file at all.
/// Images are neither read nor decoded while parsing: the converter reads
/// (image files through the same confinement) and decodes only the images
/// the rendered scene's materials use.
#include "core/input_error.h"
#include "scene/scene.h"

#include <cstdint>
#include <filesystem>
#include <span>

namespace tessera {

struct LoadOptions {
  int scene_index = -1;                    ///< −1: the file's default scene (or scene 0)
  /// Move the world origin to the scene's centre (in double, before the
  /// transforms are rounded to float) when that centre lies farther from the
  /// file's origin than 4× the scene's size: float precision then follows the
  /// scene's size, not its offset (Scene::origin_in_file records the move).
  bool rebase = true;
  uint64_t max_file_bytes = 1ull << 31;    ///< any single file read (scene, buffer, image)
  int max_texture_dimension = 16384;       ///< width or height of one decoded image
  uint64_t max_texture_pixels = 1ull << 26;  ///< pixels of one decoded image (64 Mpixel)
  uint64_t max_texture_bytes = 1ull << 31;   ///< all decoded images of the scene together
  /// Bytes the conversion may allocate for the scene (io/scene_budget.h):
  /// accessor arrays by their declared counts, decoded images by their
  /// headers, instances; checked before each is allocated, OverBudgetError
  /// (an InputError) naming what crossed it. The default sets no limit.
  uint64_t max_scene_bytes = UINT64_MAX;
  /// Nodes visited in the rendered scene (a node reached twice through a
  /// shared child counts twice); beyond it InputError naming the node.
  uint64_t max_nodes = uint64_t(1) << 20;
};

/// What checking a scene found it would cost: the bytes its conversion
/// allocates (max_scene_bytes' measure), images counted as decoded.
struct SceneCost {
  uint64_t bytes = 0;
};

/// Loads `path` (.gltf or .glb by content). Throws InputError naming the file and field.
[[nodiscard]] Scene load_gltf_file(const std::filesystem::path& path, const LoadOptions& opt = {});

/// Checks `path` as load_gltf_file would load it (the same errors and the same
/// budget): the geometry is converted and dropped, images are charged by their
/// headers and not decoded, nothing is kept. Returns what it would cost.
[[nodiscard]] SceneCost check_gltf_file(const std::filesystem::path& path, const LoadOptions& opt = {});

/// Loads a scene held in memory (glTF JSON text or GLB bytes). Every external
/// URI is refused: buffers must be data: URIs or the GLB's own chunk.
/// `name` is used in error messages.
[[nodiscard]] Scene load_gltf_memory(std::span<const uint8_t> bytes, const std::string& name,
                                     const LoadOptions& opt = {});

/// check_gltf_file for a scene held in memory.
[[nodiscard]] SceneCost check_gltf_memory(std::span<const uint8_t> bytes, const std::string& name,
                                          const LoadOptions& opt = {});

}  // namespace tessera
