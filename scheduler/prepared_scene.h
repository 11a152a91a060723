#pragma once
/// What a render builds from a scene before its first sample and a later
/// render of the same scene can reuse: the accel (BLASes and TLAS) and the
/// emissive-triangle table. Immutable once built, shared read-only by the
/// renders that use it. PreparedSceneCache keeps them for reuse across jobs,
/// keyed by the scene object and by what changes the build (accel, tlas),
/// least recently used first out under a byte budget.
#include "accel/accel.h"
#include "lights/area_lights.h"
#include "scene/scene.h"

#include <cstdint>
#include <future>
#include <list>
#include <memory>
#include <mutex>

namespace tessera {

struct PreparedScene {
  PreparedScene(const Scene& scene, TlasMode tlas, AccelType accel_type);

  double build_seconds = 0.0;  ///< what building both took (first: the builds below add to it)
  Accel accel;
  AreaLights lights;

  /// Memory held: the accel's nodes and triangle data, the light table.
  [[nodiscard]] size_t bytes() const;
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

  struct Stats {
    uint64_t hits = 0, misses = 0, evictions = 0;
    size_t bytes = 0;  ///< held by the entries now
    size_t entries = 0;
  };
  [[nodiscard]] Stats stats() const;
  [[nodiscard]] size_t budget_bytes() const { return budget_; }

 private:
  struct Entry {
    const Scene* scene;
    std::weak_ptr<const Scene> alive;  ///< the scene object the entry was built from
    TlasMode tlas;
    AccelType accel;
    std::shared_future<std::shared_ptr<const PreparedScene>> value;
    size_t bytes = 0;  ///< 0 while it is being built
    bool ready = false;
  };
  void drop_dead_and_evict();  // with mu_ held

  const size_t budget_;
  mutable std::mutex mu_;
  std::list<Entry> entries_;  ///< most recently used first
  Stats stats_;
};

}  // namespace tessera
