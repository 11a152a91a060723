#pragma once
/// glTF 2.0 (.gltf with external or data: buffers, and .glb) into a Scene.
/// File access is confined: a scene loaded from disk may read only files
/// inside its own folder; a scene given in memory may read no file at all.
/// Images are never decoded here (the foundation renders no textures; the
/// loader only records that they were present).
#include "load_error.h"
#include "scene.h"

#include <cstdint>
#include <filesystem>
#include <span>

namespace tessera {

struct LoadOptions {
  int scene_index = -1;                    ///< −1: the file's default scene (or scene 0)
  /// Move the world origin to the camera (in double, before the transforms
  /// are rounded to float) when the camera is far from the origin compared to
  /// the scene's size: float precision then follows the distance from the
  /// camera, not from the file's origin.
  bool rebase = true;
  uint64_t max_file_bytes = 1ull << 31;    ///< any single file read (scene, buffer)
};

/// Loads `path` (.gltf or .glb by content). Throws InputError naming the file and field.
[[nodiscard]] Scene load_gltf_file(const std::filesystem::path& path, const LoadOptions& opt = {});

/// Loads a scene held in memory (glTF JSON text or GLB bytes). Every external
/// URI is refused: buffers must be data: URIs or the GLB's own chunk.
/// `name` is used in error messages.
[[nodiscard]] Scene load_gltf_memory(std::span<const uint8_t> bytes, const std::string& name,
                                     const LoadOptions& opt = {});

}  // namespace tessera
