#pragma once
/// How one server's memory budget (--max-memory) is shared out, so that the
/// parts that grow with use stay inside it together:
///   a request: half the budget, for its scene as loaded (the loader's
///     max_scene_bytes: geometry by declared accessor sizes, textures by
///     their headers) and its film (kFilmBytesPerPixel per pixel); a request
///     over it is refused when it arrives (422 over_budget);
///   the scene caches: the built accels (--scene-cache-bytes) and, beside
///     them, the loaded scenes kept for later requests, each
///     min(1 GiB, budget / 8) unless --scene-cache-bytes says otherwise;
///   finished images held in memory (--ephemeral): --keep-bytes, at most a
///     quarter of the budget.
/// Jobs run one at a time, so one request's share is enough for the render
/// in progress; queued jobs hold only their request's bytes.
#include "server/server_options.h"

#include <cstdint>

namespace tessera::server {

/// Film, result image, AOV planes, live preview and encoded EXR per pixel:
/// an upper estimate of what a render holds beside its scene.
inline constexpr uint64_t kFilmBytesPerPixel = 256;

struct MemoryShares {
  uint64_t total = 0;          ///< --max-memory, 0 resolved to half the machine's memory
  uint64_t per_request = 0;    ///< one request: its scene and film
  uint64_t scene_cache = 0;    ///< built accels and light tables (PreparedSceneCache)
  uint64_t loaded_scenes = 0;  ///< loaded scenes kept for later requests (SceneLibrary)
  uint64_t kept_images = 0;    ///< finished images kept (--keep-bytes; capped when in memory)
};

/// The machine's physical memory (sysconf); 0 when it cannot be read.
[[nodiscard]] uint64_t physical_memory_bytes();

[[nodiscard]] MemoryShares memory_shares(const ServerOptions& opt);

}  // namespace tessera::server
