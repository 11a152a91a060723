#include "scheduler/render_scene.h"

#include "scheduler/flip_metric.h"
#include "scheduler/pass_runner.h"

#include "render/error_metrics.h"
#include "scheduler/progressive_plan.h"
#include "scheduler/work_progress.h"
#include "scheduler/render_session.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <optional>
#include <string>

namespace tessera {
namespace {

/// Why the image came out black, when it did: nothing emits, or nothing that
/// emits or is lit is in view.
std::optional<std::string> black_image_warning(const Film& film, const RenderSession& session) {
  for (const FilmPixel& p : film.pixels())
    for (int c = 0; c < 3; ++c)
      if (p.sum[c] != 0.0) return std::nullopt;
  const LightSampler& lights = session.integrator().lights();
  const bool emitters = lights.has_area() || lights.has_punctual();
  const EnvironmentLight* env = session.environment();
  if (!emitters && (!env || env->is_black()))
    return "the image is black: nothing in the scene emits light and there is no environment "
           "(config.environment \"none\" or black); give the scene a light or set environment to \"auto\" or [r, g, b]";
  uint64_t opaque = 0;
  for (const FilmPixel& p : film.pixels()) opaque += p.opaque;
  if (opaque == 0)
    return "the image is black: no camera ray hit the scene (nothing is in view); the config key camera "
           "chooses the view (\"auto\" frames the scene)";
  return "the image is black: no light reaches the camera (lights blocked, facing away, or max_depth too small)";
}

double now_seconds(const RenderCallbacks& cb) {
  if (cb.clock) return cb.clock();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The samples each pixel took: their least, mean and most.
void record_sample_counts(const Film& film, RenderStats& st) {
  const std::vector<uint32_t>& taken = film.samples_taken();
  const auto [lo, hi] = std::minmax_element(taken.begin(), taken.end());
  st.samples_per_pixel = *hi;
  st.spp_min = *lo;
  st.spp_max = *hi;
  st.spp_mean = double(std::accumulate(taken.begin(), taken.end(), uint64_t(0))) / double(taken.size());
}

}  // namespace

ScheduleResult run_pass_locally(RenderSession& session, const PassWork& w) {
  return w.plan.has_counts() ? session.add_samples(w.plan.per_pixel.counts, w.progress, w.cancel, w.tile_done, w.closed)
                             : session.add_samples(w.plan.uniform, w.progress, w.cancel, w.tile_done, w.closed);
}

std::unique_ptr<RenderSession> make_render_session(ArenaPool& pool, const Scene& scene, const RenderConfig& cfg,
                                                   const RenderCallbacks& cb) {
  const std::shared_ptr<const EnvironmentLight> image_environment =
      cb.environment ? std::shared_ptr<const EnvironmentLight>(cb.environment, &cb.environment->light) : nullptr;
  return std::make_unique<RenderSession>(pool, scene, cfg, image_environment, cb.prepared);
}

RenderResult render_scene(ArenaPool& pool, const Scene& scene, const RenderConfig& cfg, const RenderCallbacks& cb) {
  return render_scene_with(pool, scene, cfg, cb, run_pass_locally);
}

RenderResult render_scene_with(ArenaPool& pool, const Scene& scene, const RenderConfig& cfg, const RenderCallbacks& cb,
                               const PassRunner& run) {
  RenderResult out;
  RenderStats& st = out.stats;
  const std::unique_ptr<RenderSession> owned = make_render_session(pool, scene, cfg, cb);
  RenderSession& session = *owned;
  if (cb.reference) check_same_size(session.film(), *cb.reference, "reference");
  st.build_seconds = session.build_seconds();
  st.accel_cached = session.reused_prepared() && cb.prepared_reused;
  if (session.reused_prepared() && !cb.prepared_reused) st.build_seconds += cb.prepared->build_seconds;
  if (cb.environment) {
    st.environment_cached = cb.environment_reused;
    if (!cb.environment_reused) st.build_seconds += cb.environment->build_seconds;
  }
  st.accel = session.accel().info();
  st.lights = session.lights().size();
  st.instances = scene.instances.size();
  for (const Mesh& m : scene.meshes) st.triangles += m.triangle_count();
  st.instanced_triangles = scene.instanced_triangle_count();
  st.warnings = scene.warnings;
  const std::vector<std::string>& camera_warnings = session.integrator().camera_warnings();
  st.warnings.insert(st.warnings.end(), camera_warnings.begin(), camera_warnings.end());
  const std::vector<std::string>& env_warnings = session.environment_warnings();
  st.warnings.insert(st.warnings.end(), env_warnings.begin(), env_warnings.end());
  const SceneFeatures& features = session.integrator().features();
  st.features_used = features.used_names;
  st.features_left_out = features.left_out_names;
  st.features_used.push_back("accel: " + std::string(accel_type_name(st.accel.accel)) + " (" + st.accel.isa +
                             " node test), config.accel");
  (st.accel.tlas_used ? st.features_used : st.features_left_out).push_back("tlas: " + st.accel.tlas_reason);
  if (session.integrator().lights().empty())
    st.features_left_out.push_back("next-event estimation: the scene has no light to sample");
  st.variant = kRenderVariants[session.integrator().variant()].name;
  st.punctual_lights = scene.punctual_lights.size();
  st.textures = scene.textures.size();
  st.texture_bytes = scene.texture_bytes();
  if (cfg.clamp > 0.0f) st.warnings.push_back("clamp " + std::to_string(cfg.clamp) + " is on: sample values are clamped (biased)");

  const size_t n_tiles = session.tiles().size();
  const int threads = session.threads();
  out.tile_records.resize(n_tiles);
  st.thread_busy_seconds.assign(size_t(threads), 0.0);
  st.thread_tiles.assign(size_t(threads), 0);
  st.progressive = cfg.progressive();
  st.time_limit_s = cfg.time_limit_s;
  st.relmse_epsilon = kRelMseEpsilon;

  const double t0 = now_seconds(cb);
  const auto elapsed = [&] { return now_seconds(cb) - t0; };
  const uint64_t pixels = uint64_t(cfg.width) * uint64_t(cfg.height);
  RenderSession::TileGate closed;
  double tile_estimate = 0.0;  // seconds one tile of the running pass is predicted to take on its thread
  for (;;) {
    PassPlan plan;
    if (st.progressive) {
      plan = next_progressive_pass(cfg, st.passes, session.film());
    } else if (st.passes.empty()) {
      plan.uniform = samples_per_round(cfg);
      plan.samples = plan.uniform * pixels;
    }
    if (plan.stop()) {
      st.stop_reason = plan.reason;
      break;
    }
    ProgressFn progress = cb.progress;
    if (cb.work_done) {
      const uint64_t pass_spp = (plan.samples + pixels - 1) / pixels;
      progress = [&, pass_spp](size_t done, size_t total) {
        if (cb.progress) cb.progress(done, total);
        cb.work_done(planned_work_fraction(cfg, st.passes, pass_spp, total ? double(done) / double(total) : 1.0, elapsed()));
      };
    }
    tile_estimate = plan.predicted_seconds * double(threads) / double(n_tiles);
    ScheduleResult sr = run(session, PassWork{plan, progress, cb.cancel, cb.tile_done, closed});
    // From the second pass on no tile starts that is predicted to end past
    // the time limit: the first always completes, so the image has at least
    // its samples everywhere.
    if (cfg.time_limit_s > 0.0 && !closed)
      closed = [&] { return elapsed() + tile_estimate >= cfg.time_limit_s; };
    st.counters += sr.counters;
    for (size_t i = 0; i < n_tiles; ++i) {  // a tile's cost over all passes
      out.tile_records[i].seconds += sr.tiles[i].seconds;
      out.tile_records[i].cpu_seconds += sr.tiles[i].cpu_seconds;
      out.tile_records[i].rays += sr.tiles[i].rays;
      if (sr.tiles[i].thread >= 0) out.tile_records[i].thread = sr.tiles[i].thread;
    }
    for (size_t t = 0; t < size_t(threads); ++t) {
      st.thread_busy_seconds[t] += sr.thread_busy_seconds[t];
      st.thread_tiles[t] += sr.thread_tiles[t];
    }
    st.tiles_cut += sr.tiles_cut;
    st.render_seconds = elapsed();
    if (sr.cancelled) {
      st.cancelled = true;
      st.stop_reason = StopReason::Cancelled;
      break;
    }
    const std::vector<uint32_t>& taken = session.film().samples_taken();
    PassRecord p;
    p.spp = *std::max_element(taken.begin(), taken.end());
    p.samples = std::accumulate(taken.begin(), taken.end(), uint64_t(0));
    p.seconds = st.render_seconds;
    p.est_relmse = estimated_relmse(session.film());
    if (cb.reference) p.relmse = reference_error(session.film(), *cb.reference).relmse;
    p.active = plan.has_counts() ? plan.per_pixel.active : size_t(pixels);
    st.passes.push_back(p);
    if (cb.pass_done) cb.pass_done(p);
    if (sr.tiles_cut > 0) {
      st.stop_reason = StopReason::TimeLimit;
      break;
    }
  }
  // A progressive render's time runs to its last decision (the estimates
  // between passes count against its budget); a plain one's is the tile loop.
  if (st.progressive) st.render_seconds = elapsed();

  st.threads = threads;
  for (size_t t = 0; t < size_t(threads); ++t) st.threads_used += st.thread_tiles[t] > 0;
  st.tiles = n_tiles;
  record_sample_counts(session.film(), st);
  if (!st.passes.empty()) st.est_relmse = st.passes.back().est_relmse;
  if (cb.reference) {
    const ReferenceError e = reference_error(session.film(), *cb.reference);
    st.mse = e.mse;
    st.relmse = e.relmse;
    st.reference = cb.reference_name;
    if (st.est_relmse && e.relmse > 0.0) st.est_relmse_bias = *st.est_relmse / e.relmse;
    if (cb.flip && !st.cancelled) {
      const FlipResult f = hdr_flip(session.film().image(), *cb.reference);
      st.flip = f.value;
      st.flip_note = f.note;
    }
  }
  if (!st.cancelled) {
    if (const std::optional<std::string> w = black_image_warning(session.film(), session)) st.warnings.push_back(*w);
  }
  out.film = std::move(session.film());
  return out;
}

}  // namespace tessera
