#pragma once
/// How the dispatcher renders a job: on this process's threads
/// (render_here), or across the ranks of `tessera serve --mpi`
/// (tools/serve_ranks.h), which adds its own keys to the stats.
#include "scheduler/arena_pool.h"
#include "scheduler/render_scene.h"
#include "server/job.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace tessera::server {

struct RenderedFrame {
  RenderResult render;
  nlohmann::json extra_stats;           ///< keys added to the stats document (an object, or null)
  std::vector<uint64_t> rank_tiles;     ///< tiles each rank rendered; empty when rendered here alone
};

/// One job's frame: `request` is the job's, loaded (another process loads
/// the same from job.request_body()).
using FrameRenderer = std::function<RenderedFrame(ArenaPool& pool, const Job& job, const RenderRequest& request,
                                                  const RenderConfig& cfg, const RenderCallbacks& cb)>;

/// render_scene() on this process.
[[nodiscard]] inline RenderedFrame render_here(ArenaPool& pool, const Job&, const RenderRequest& request,
                                               const RenderConfig& cfg, const RenderCallbacks& cb) {
  return {render_scene(pool, *request.scene.scene, cfg, cb), nullptr, {}};
}

}  // namespace tessera::server
