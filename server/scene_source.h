#pragma once
/// Where a request's scene comes from: {"name": N} (a file in the server's
/// scene folder), {"gltf": {...}} (a whole glTF document inline, buffers as
/// data: URIs) or {"glb_base64": "..."}. Named scenes may read only files in
/// the scene folder; inline scenes may read no file at all (core's sandboxed
/// loader). Loaded scenes are cached, named ones keyed by file, size and
/// time, inline ones by the SHA-256 of what was sent: a scene sent again is
/// the same scene object, so the jobs on it also share its built accel
/// (the dispatcher's prepared-scene cache).
#include "server/json_body.h"
#include "scene/scene.h"

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace tessera::server {

struct LoadedScene {
  std::shared_ptr<const Scene> scene;
  std::string label;          ///< "cornell-bunny", "inline glTF", "inline GLB"
  double load_seconds = 0.0;  ///< 0 for a cache hit
  /// The folder a named scene lives in (config `reference` is read from
  /// inside it); empty for inline scenes, which may read no file.
  std::filesystem::path folder;
};

struct SceneEntry {
  std::string name;
  std::string file;  ///< file name inside the folder
  uint64_t bytes = 0;
};

class SceneLibrary {
 public:
  explicit SceneLibrary(std::filesystem::path dir);

  /// The .gltf and .glb files in the folder, by name (file name without extension).
  [[nodiscard]] std::vector<SceneEntry> list() const;
  /// Resolves a SCENE object; throws ApiError (400/403/404/422) naming the field.
  [[nodiscard]] LoadedScene load(const Json& spec, int scene_index);

  /// A scene name is 1–128 of [A-Za-z0-9._-], not starting with '.', so it
  /// cannot name a path outside the folder.
  [[nodiscard]] static bool valid_name(const std::string& name);

 private:
  LoadedScene load_named(const std::string& name, int scene_index);
  /// "name:N", "gltf:SHA256" or "glb:SHA256", and the scene index.
  using CacheKey = std::pair<std::string, int>;
  /// The cached scene of `key` if its file still has `mtime` and `size` (both default for inline scenes).
  std::shared_ptr<const Scene> cached(const CacheKey& key, std::filesystem::file_time_type mtime, uint64_t size);
  void remember(const CacheKey& key, std::filesystem::file_time_type mtime, uint64_t size, std::shared_ptr<const Scene> scene);

  std::filesystem::path dir_;
  struct Cached {
    std::filesystem::file_time_type mtime;
    uint64_t size = 0;
    std::shared_ptr<const Scene> scene;
    uint64_t last_use = 0;
  };
  std::mutex mu_;
  std::map<CacheKey, Cached> cache_;
  uint64_t use_clock_ = 0;
  static constexpr size_t kCacheEntries = 8;
};

}  // namespace tessera::server
