#include "server/memory_budget.h"

#include <unistd.h>

#include <algorithm>

namespace tessera::server {

uint64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? uint64_t(pages) * uint64_t(page) : 0;
}

MemoryShares memory_shares(const ServerOptions& opt) {
  MemoryShares s;
  // Without a reading of the machine: 8 GiB, as if it had 16.
  s.total = opt.max_memory > 0 ? opt.max_memory : physical_memory_bytes() / 2;
  if (s.total == 0) s.total = 8ull << 30;
  s.per_request = s.total / 2;
  const uint64_t cache = std::min<uint64_t>(1ull << 30, s.total / 8);
  s.scene_cache = opt.scene_cache_bytes == ServerOptions::kFromBudget ? cache : opt.scene_cache_bytes;
  s.loaded_scenes = s.scene_cache;
  // Images on disk cost no memory; in memory they are held to a quarter.
  s.kept_images = opt.data_dir.empty() ? std::min(opt.keep_bytes, s.total / 4) : opt.keep_bytes;
  return s;
}

}  // namespace tessera::server
