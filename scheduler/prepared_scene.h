#pragma once
/// What a render builds before its first sample and a later render can
/// reuse: from a scene, the accel (BLASes and TLAS) and the emissive-triangle
/// table; from an image environment, its light (the map with its sampling
/// distribution). Immutable once built, shared read-only by the renders that
/// use them. PreparedSceneCache keeps both for reuse across jobs, least
/// recently used first out under one byte budget: scenes keyed by the scene
/// object and by what changes the build (accel, tlas), environments by the
/// map's identity and the spec's strength and rotation.
#include "accel/accel.h"
#include "core/image.h"
#include "lights/area_lights.h"
#include "lights/environment_light.h"
#include "render/environment_choice.h"
#include "scene/scene.h"

#include <cstdint>
#include <functional>
#include <future>
#include <list>
#include <memory>
#include <mutex>
#include <string>

namespace tessera {

struct PreparedScene {
  PreparedScene(const Scene& scene, TlasMode tlas, AccelType accel_type);

  double build_seconds = 0.0;  ///< what building both took (first: the builds below add to it)
  Accel accel;
  AreaLights lights;

  /// Memory held: the accel's nodes and triangle data, the light table.
  [[nodiscard]] size_t bytes() const;
};

struct PreparedEnvironment {
  /// image_environment(spec, map), timed.
  PreparedEnvironment(const EnvironmentSpec& spec, const RgbImage& map);

  double build_seconds = 0.0;  ///< what building the light took (first: the build below sets it)
  EnvironmentLight light;

  [[nodiscard]] size_t bytes() const { return light.bytes(); }
};

class PreparedSceneCache {
 public:
  /// A budget of 0 keeps nothing (every get() builds).
  explicit PreparedSceneCache(size_t budget_bytes) : budget_(budget_bytes) {}

  struct Lookup {
    std::shared_ptr<const PreparedScene> prepared;
    bool hit = false;  ///< built before, by another get()
  };
  /// The prepared `scene` for `tlas` and `accel`, built now unless cached.
  /// Thread-safe; a key that is being built is built once, and later askers
  /// wait for it. An entry lives while its scene object does (a named scene
  /// whose file changed is a new object) and its bytes fit the budget.
  /// Throws what the build throws (nothing is cached then).
  [[nodiscard]] Lookup get(const std::shared_ptr<const Scene>& scene, TlasMode tlas, AccelType accel);

  struct EnvironmentLookup {
    std::shared_ptr<const PreparedEnvironment> prepared;
    bool hit = false;
  };
  /// The prepared environment known by `key`, built by `build()` unless
  /// cached. `key` must change whenever what build() reads does (the map's
  /// file or bytes, strength, rotation); the entry stays until evicted.
  /// Thread-safe and built once per key, as get(); throws what build()
  /// throws (nothing is cached then).
  [[nodiscard]] EnvironmentLookup get_environment(
      const std::string& key, const std::function<std::shared_ptr<const PreparedEnvironment>()>& build);

  struct Stats {
    uint64_t hits = 0, misses = 0, evictions = 0;  ///< scenes' lookups (evictions: of any entry)
    uint64_t environment_hits = 0, environment_misses = 0;
    size_t bytes = 0;  ///< held by the entries now
    size_t entries = 0;
  };
  [[nodiscard]] Stats stats() const;
  [[nodiscard]] size_t budget_bytes() const { return budget_; }

 private:
  using Value = std::shared_ptr<const void>;
  struct Entry {
    std::string key;
    /// The scene object a scene's entry was built from: the entry dies
    /// with it. Environments' entries have none and never die.
    std::weak_ptr<const void> alive;
    bool tied = false;
    std::shared_future<Value> value;
    size_t bytes = 0;  ///< 0 while it is being built
    bool ready = false;
  };
  /// The value for `key`, found (hit) or built by `build` once; `bytes`
  /// measures a built value. Counts into `hits`/`misses`.
  std::pair<Value, bool> get_or_build(const std::string& key, const std::shared_ptr<const void>& alive,
                                      const std::function<Value()>& build, size_t (*bytes)(const void*),
                                      uint64_t& hits, uint64_t& misses);
  void drop_dead_and_evict();  // with mu_ held

  const size_t budget_;
  mutable std::mutex mu_;
  std::list<Entry> entries_;  ///< most recently used first
  Stats stats_;
};

}  // namespace tessera
