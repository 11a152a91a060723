#pragma once
/// Who renders a pass's tiles. render_scene() runs its pass loop (plain,
/// progressive and adaptive passes, the time gate, the stats) over a
/// PassRunner: by default this process's threads (RenderSession::add_samples);
/// a distributed render (cluster/) passes one that also hands tiles to other
/// processes, and so keeps the same loop and the same stats.
#include "scheduler/render_scene.h"

#include <functional>
#include <memory>

namespace tessera {

/// One pass as the loop asks for it: the plan (uniform or per-pixel counts)
/// and the callbacks add_samples takes.
struct PassWork {
  const PassPlan& plan;
  const ProgressFn& progress;
  const CancelToken* cancel;
  const RenderSession::TileDoneFn& tile_done;
  const RenderSession::TileGate& closed;
};

/// Renders one pass into session.film(); the result's per-thread vectors
/// have one entry per local arena slot (session.threads()).
using PassRunner = std::function<ScheduleResult(RenderSession& session, const PassWork& work)>;

/// The pass on this process's threads: RenderSession::add_samples.
[[nodiscard]] ScheduleResult run_pass_locally(RenderSession& session, const PassWork& work);

/// render_scene() with the passes run by `run`.
[[nodiscard]] RenderResult render_scene_with(ArenaPool& pool, const Scene& scene, const RenderConfig& cfg,
                                             const RenderCallbacks& cb, const PassRunner& run);

/// The session render_scene_with() builds for these arguments, for a
/// process that renders tiles of someone else's pass loop.
[[nodiscard]] std::unique_ptr<RenderSession> make_render_session(ArenaPool& pool, const Scene& scene,
                                                                 const RenderConfig& cfg, const RenderCallbacks& cb);

}  // namespace tessera
