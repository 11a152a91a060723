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

PreparedSceneCache::Lookup PreparedSceneCache::get(const std::shared_ptr<const Scene>& scene, TlasMode tlas,
                                                   AccelType accel) {
  std::promise<std::shared_ptr<const PreparedScene>> promise;
  {
    std::unique_lock lock(mu_);
    drop_dead_and_evict();
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (it->scene != scene.get() || it->tlas != tlas || it->accel != accel || it->alive.lock() != scene) continue;
      entries_.splice(entries_.begin(), entries_, it);  // most recently used
      ++stats_.hits;
      const auto value = it->value;
      lock.unlock();
      return {value.get(), true};
    }
    ++stats_.misses;
    if (budget_ == 0) {
      lock.unlock();
      return {std::make_shared<const PreparedScene>(*scene, tlas, accel), false};
    }
    entries_.push_front(Entry{scene.get(), scene, tlas, accel, promise.get_future().share()});
  }
  // Built outside the lock: other scenes' lookups go on; this key's wait on the future.
  std::shared_ptr<const PreparedScene> built;
  try {
    built = std::make_shared<const PreparedScene>(*scene, tlas, accel);
  } catch (...) {
    promise.set_exception(std::current_exception());
    std::lock_guard lock(mu_);
    entries_.remove_if([&](const Entry& e) { return !e.ready && e.scene == scene.get() && e.tlas == tlas && e.accel == accel; });
    throw;
  }
  promise.set_value(built);
  std::lock_guard lock(mu_);
  for (Entry& e : entries_)
    if (!e.ready && e.scene == scene.get() && e.tlas == tlas && e.accel == accel) {
      e.ready = true;
      e.bytes = built->bytes();
    }
  drop_dead_and_evict();
  return {built, false};
}

void PreparedSceneCache::drop_dead_and_evict() {
  // An entry whose scene object is gone can never be asked for again.
  entries_.remove_if([](const Entry& e) { return e.ready && e.alive.expired(); });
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
