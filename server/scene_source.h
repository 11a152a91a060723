#pragma once
/// Where a request's scene comes from: {"name": N} (a file in the server's
/// scene folder), {"gltf": {...}} (a whole glTF document inline, buffers as
/// data: URIs) or {"glb_base64": "..."}. Named scenes may read only files in
/// the scene folder; inline scenes may read no file at all (core's sandboxed
/// loader). Loaded scenes are cached, named ones keyed by file, size and
/// time, inline ones by the SHA-256 of what was sent: a scene sent again is
/// the same scene object, so the jobs on it also share its built accel
/// (the dispatcher's prepared-scene cache). The cache holds at most
/// `cache_bytes` of scenes (their arrays' bytes), least recently used out.
/// A scene can also be checked without loading it: parsed and converted
/// with images charged by their headers, not decoded, and nothing kept
/// but its cost, so a request can be accepted or refused before it is paid.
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

/// What check() found: the scene's label and folder as load() gives them,
/// and its cost (LoadOptions::max_scene_bytes' measure).
struct SceneCheck {
  std::string label;
  std::filesystem::path folder;
  uint64_t bytes = 0;
};

struct SceneEntry {
  std::string name;
  std::string file;  ///< file name inside the folder
  uint64_t bytes = 0;
};

class SceneLibrary {
 public:
  explicit SceneLibrary(std::filesystem::path dir, uint64_t cache_bytes = UINT64_MAX);

  /// The .gltf and .glb files in the folder, by name (file name without extension).
  [[nodiscard]] std::vector<SceneEntry> list() const;
  /// Resolves a SCENE object; throws ApiError (400/403/404/422) naming the
  /// field, 422 over_budget when loading it would take more than `max_bytes`.
  [[nodiscard]] LoadedScene load(const Json& spec, int scene_index, uint64_t max_bytes = UINT64_MAX);
  /// The errors load() would throw, and the cost, without loading: a scene
  /// cached (or checked before, unchanged) is not read again.
  [[nodiscard]] SceneCheck check(const Json& spec, int scene_index, uint64_t max_bytes = UINT64_MAX);

  /// A scene name is 1–128 of [A-Za-z0-9._-], not starting with '.', so it
  /// cannot name a path outside the folder.
  [[nodiscard]] static bool valid_name(const std::string& name);

 private:
  /// "name:N", "gltf:SHA256" or "glb:SHA256", and the scene index.
  using CacheKey = std::pair<std::string, int>;
  /// A SCENE object resolved to what it names: its cache key and version,
  /// and the file (named) or bytes (inline) to load it from.
  struct Source {
    CacheKey key;
    std::filesystem::file_time_type mtime{};  ///< default for inline scenes
    uint64_t size = 0;
    std::string label, field;
    std::filesystem::path folder, path;  ///< named scenes only
    std::vector<uint8_t> bytes;          ///< inline scenes only
  };
  [[nodiscard]] Source resolve(const Json& spec, int scene_index) const;
  [[nodiscard]] Source resolve_named(const std::string& name, int scene_index) const;
  /// The cached scene of `key` if its file still has `mtime` and `size` (both default for inline scenes).
  std::shared_ptr<const Scene> cached(const Source& src);
  void remember(const Source& src, std::shared_ptr<const Scene> scene);

  std::filesystem::path dir_;
  uint64_t cache_bytes_;
  struct Cached {
    std::filesystem::file_time_type mtime;
    uint64_t size = 0;
    std::shared_ptr<const Scene> scene;
    uint64_t bytes = 0;
    uint64_t last_use = 0;
  };
  struct Checked {
    std::filesystem::file_time_type mtime;
    uint64_t size = 0;
    uint64_t bytes = 0;  ///< the scene's cost
  };
  std::mutex mu_;
  std::map<CacheKey, Cached> cache_;
  uint64_t cached_bytes_ = 0;
  std::map<CacheKey, Checked> checked_;  ///< scenes that passed check(), by their cost
  uint64_t use_clock_ = 0;
  static constexpr size_t kCacheEntries = 8;
  static constexpr size_t kCheckedEntries = 256;
};

}  // namespace tessera::server
