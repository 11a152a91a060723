#include "scheduler/prepared_scene.h"

#include <chrono>

namespace tessera {

PreparedScene::PreparedScene(const Scene& scene, TlasMode tlas, AccelType accel_type)
    : accel([&] {
        const auto t0 = std::chrono::steady_clock::now();
        Accel a(scene, tlas, accel_type);
        build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return a;
      }()),
      lights([&] {
        const auto t0 = std::chrono::steady_clock::now();
        AreaLights l(scene);
        build_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return l;
      }()) {}

size_t PreparedScene::bytes() const {
  // The light table: per emissive triangle its record, cdf and pmf entries.
  const size_t light_bytes = lights.size() * (sizeof(EmissiveTriangle) + 2 * sizeof(float));
  return sizeof(PreparedScene) + accel.info().memory_bytes + light_bytes;
}

PreparedEnvironment::PreparedEnvironment(const EnvironmentSpec& spec, const RgbImage& map)
    : light([&] {
        const auto t0 = std::chrono::steady_clock::now();
        EnvironmentLight l = image_environment(spec, map);
        build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return l;
      }()) {}

std::pair<PreparedSceneCache::Value, bool> PreparedSceneCache::get_or_build(const std::string& key,
                                                                            const std::shared_ptr<const void>& alive,
                                                                            const std::function<Value()>& build,
                                                                            size_t (*bytes)(const void*), uint64_t& hits,
                                                                            uint64_t& misses) {
  std::promise<Value> promise;
  {
    std::unique_lock lock(mu_);
    drop_dead_and_evict();
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      // A scene's key holds its address, which a later scene object may
      // reuse: the entry answers only while its own object lives.
      if (it->key != key || (it->tied && it->alive.lock() != alive)) continue;
      entries_.splice(entries_.begin(), entries_, it);  // most recently used
      ++hits;
      const auto value = it->value;
      lock.unlock();
      return {value.get(), true};
    }
    ++misses;
    if (budget_ == 0) {
      lock.unlock();
      return {build(), false};
    }
    Entry e;
    e.key = key;
    e.alive = alive;
    e.tied = alive != nullptr;
    e.value = promise.get_future().share();
    entries_.push_front(std::move(e));
  }
  // Built outside the lock: other keys' lookups go on; this key's wait on the future.
  const auto building = [&](const Entry& e) { return !e.ready && e.key == key; };
  Value built;
  try {
    built = build();
  } catch (...) {
    promise.set_exception(std::current_exception());
    std::lock_guard lock(mu_);
    entries_.remove_if(building);
    throw;
  }
  promise.set_value(built);
  std::lock_guard lock(mu_);
  for (Entry& e : entries_)
    if (building(e)) {
      e.ready = true;
      e.bytes = bytes(built.get());
    }
  drop_dead_and_evict();
  return {built, false};
}

PreparedSceneCache::Lookup PreparedSceneCache::get(const std::shared_ptr<const Scene>& scene, TlasMode tlas,
                                                   AccelType accel) {
  const std::string key = "scene " + std::to_string(reinterpret_cast<uintptr_t>(scene.get())) + " tlas " +
                          std::to_string(int(tlas)) + " accel " + std::to_string(int(accel));
  const auto [value, hit] = get_or_build(
      key, scene, [&]() -> Value { return std::make_shared<const PreparedScene>(*scene, tlas, accel); },
      [](const void* p) { return static_cast<const PreparedScene*>(p)->bytes(); }, stats_.hits, stats_.misses);
  return {std::static_pointer_cast<const PreparedScene>(value), hit};
}

PreparedSceneCache::EnvironmentLookup PreparedSceneCache::get_environment(
    const std::string& key, const std::function<std::shared_ptr<const PreparedEnvironment>()>& build) {
  const auto [value, hit] = get_or_build(
      "environment " + key, nullptr, [&]() -> Value { return build(); },
      [](const void* p) { return static_cast<const PreparedEnvironment*>(p)->bytes(); }, stats_.environment_hits,
      stats_.environment_misses);
  return {std::static_pointer_cast<const PreparedEnvironment>(value), hit};
}

void PreparedSceneCache::drop_dead_and_evict() {
  // An entry whose scene object is gone can never be asked for again.
  entries_.remove_if([](const Entry& e) { return e.ready && e.tied && e.alive.expired(); });
  size_t total = 0;
  for (const Entry& e : entries_) total += e.bytes;
  // Least recently used first out; entries being built are never evicted.
  for (auto it = entries_.end(); total > budget_ && it != entries_.begin();) {
    --it;
    if (!it->ready) continue;
    total -= it->bytes;
    it = entries_.erase(it);
    ++stats_.evictions;
  }
  stats_.bytes = total;
  stats_.entries = entries_.size();
}

PreparedSceneCache::Stats PreparedSceneCache::stats() const {
  std::lock_guard lock(mu_);
  return stats_;
}

}  // namespace tessera
