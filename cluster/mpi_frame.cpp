#include "cluster/mpi_frame.h"

#include "cluster/distributed_pass.h"
#include "cluster/link_probe.h"
#include "cluster/tile_worker.h"
#include "scheduler/pass_runner.h"

#include <numeric>

namespace tessera::cluster {

FrameResult render_frame(const MpiRuntime& mpi, ArenaPool& pool, const Scene& scene, const RenderConfig& cfg,
                         const RenderCallbacks& cb, double rank_timeout_s, bool probe_link) {
  FrameResult out;
  const int threads = cfg.resolved_threads();
  if (mpi.size() == 1) {
    out.render = render_scene(pool, scene, cfg, cb);
    const RenderStats& st = out.render->stats;
    out.cluster.rank_tiles[0] = std::accumulate(st.thread_tiles.begin(), st.thread_tiles.end(), uint64_t(0));
    out.cluster.rank_busy_seconds[0] =
        std::accumulate(st.thread_busy_seconds.begin(), st.thread_busy_seconds.end(), 0.0);
    out.cluster.finish(threads, st.render_seconds);
    return out;
  }
  const LinkFigures link = probe_link ? probe_links(mpi) : LinkFigures{};
  if (!mpi.root()) {
    const std::unique_ptr<RenderSession> session = make_render_session(pool, scene, cfg, cb);
    serve_tiles(pool, *session);
    return out;
  }
  DistributedPasses passes(mpi, pool, cfg, rank_timeout_s);
  try {
    out.render = render_scene_with(pool, scene, cfg, cb,
                                   [&](RenderSession& s, const PassWork& w) { return passes.run(s, w); });
  } catch (const std::exception& e) {
    if (passes.tiles_held()) throw RanksInDoubt(e.what());
    try {
      passes.stop_workers();
    } catch (const std::exception& stop) {
      throw RanksInDoubt(stop.what());
    }
    throw;
  }
  try {
    passes.stop_workers();
  } catch (const std::exception& e) {
    throw RanksInDoubt(e.what());
  }
  out.cluster = passes.stats(threads);
  out.cluster.link_latency_s = link.latency_s;
  out.cluster.link_bytes_per_s = link.bytes_per_s;
  return out;
}

}  // namespace tessera::cluster
