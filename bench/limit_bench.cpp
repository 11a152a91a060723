#include "bench/limit_bench.h"

#include "accel/accel.h"
#include "bench/bench_util.h"
#include "core/input_error.h"
#include "lights/area_lights.h"
#include "render/environment_choice.h"
#include "render/path_integrator.h"
#include "render/ray_recorder.h"
#include "scheduler/render_scene.h"
#include "scheduler/tile_order.h"
#if defined(TESSERA_HAVE_EMBREE)
#include "bench/embree_tracer.h"
#endif

#include <cstdarg>
#include <cstdio>
#include <stdexcept>

namespace tessera::bench {
namespace {

using nlohmann::json;

/// The config's fixed passes, or InputError naming what cannot be replayed.
void check_replayable(const RenderConfig& cfg) {
  const auto refuse = [](const char* key, const char* why) {
    throw InputError(InputError::Kind::Invalid, std::string("config.") + key,
                     std::string("config.") + key + ": tessera bench limit replays one fixed-spp render (" + why + ")");
  };
  if (cfg.time_limit_s > 0.0) refuse("time_limit_s", "a time limit sizes its passes by the clock");
  if (cfg.target_relmse > 0.0) refuse("target_relmse", "a target sizes its passes by the error");
  if (cfg.adaptive.enabled()) refuse("adaptive", "adaptive passes depend on the film between them");
}

struct Kinds {
  double camera = 0.0, bounce = 0.0, shadow = 0.0;
  [[nodiscard]] double total() const { return camera + bounce + shadow; }
  [[nodiscard]] json to_json() const {
    return {{"camera", camera}, {"bounce", bounce}, {"shadow", shadow}, {"total", total()}};
  }
};

/// Thread CPU seconds to trace `rays` with `trace(ray)`; the results feed
/// `hits` so that no query is optimised away.
template <class Trace>
[[gnu::noinline]] double time_rays(const std::vector<RecordedRay>& rays, size_t& hits, const Trace& trace) {
  const double t0 = thread_cpu_seconds();
  for (const RecordedRay& r : rays) hits += trace(r) ? 1 : 0;
  return thread_cpu_seconds() - t0;
}

}  // namespace

json run_limit_bench(const std::string& scene_path, const Scene& scene, RenderConfig cfg) {
  check_replayable(cfg);
  cfg.threads = 1;
#if !defined(TESSERA_HAVE_EMBREE)
  (void)scene_path;
  (void)scene;
  throw std::runtime_error("tessera bench limit compares against Embree 3, which this build lacks (install "
                           "libembree-dev and build again)");
#else
  // 1. The render on its one thread, in process CPU time, what it builds
  // made before: the accel (a build may use every core) and the shading
  // tables its materials need (process-wide, built by the first session).
  const auto prepared = std::make_shared<const PreparedScene>(scene, cfg.tlas, cfg.accel);
  ArenaPool pool;
  { const RenderSession tables(pool, scene, cfg, nullptr, prepared); }
  RenderCallbacks cb;
  cb.prepared = prepared;
  const double cpu0 = process_cpu_seconds();
  const RenderResult rendered = render_scene(pool, scene, cfg, cb);
  const double render = process_cpu_seconds() - cpu0;
  const RenderStats& st = rendered.stats;

  // 2. Its rays: every tile in the render's order, each with all its samples.
  const Accel& accel = prepared->accel;
  const AreaLights& lights = prepared->lights;
  std::vector<std::string> warnings;
  const std::shared_ptr<const EnvironmentLight> env =
      make_environment(cfg.environment, nullptr, !lights.empty() || !scene.punctual_lights.empty(), warnings);
  const PathIntegrator integrator(scene, accel, lights, cfg, env.get(), cfg.environment.visible);
  RayRecorder rec;
  TraceCounters recorded;
  for (const Tile& t : make_tiles(cfg.width, cfg.height, cfg.tile_size, cfg.tile_order))
    integrator.record_tile(t, rec, recorded, 0, cfg.samples_per_pixel());
  const bool same_rays = rec.camera_rays.size() == st.counters.camera_rays &&
                         rec.bounce_rays.size() == st.counters.bounce_rays &&
                         rec.shadow_rays.size() == st.counters.shadow_rays;

  // 3. The same rays alone: Embree, then the render's own accel.
  RendererFpMode fp;
  const bool flat = scene.instanced_triangle_count() <= 20'000'000;
  const EmbreeTracer embree(scene, flat ? EmbreeTracer::Layout::Flat : EmbreeTracer::Layout::Instanced);
  size_t embree_hits = 0, own_hits = 0;
  const auto embree_closest = [&](const RecordedRay& r) {
    float t = 0.0f;
    return embree.intersect(r, t);
  };
  const auto embree_any = [&](const RecordedRay& r) { return embree.occluded(r); };
  TraceCounters tc;
  const auto own_closest = [&](const RecordedRay& r) {
    Ray ray(r.origin, r.direction, r.tmax);
    SurfaceHit h;
    return accel.intersect(ray, h, tc);
  };
  const auto own_any = [&](const RecordedRay& r) { return accel.occluded(Ray(r.origin, r.direction, r.tmax), tc); };
  Kinds e, own;
  e.camera = time_rays(rec.camera_rays, embree_hits, embree_closest);
  own.camera = time_rays(rec.camera_rays, own_hits, own_closest);
  e.bounce = time_rays(rec.bounce_rays, embree_hits, embree_closest);
  own.bounce = time_rays(rec.bounce_rays, own_hits, own_closest);
  e.shadow = time_rays(rec.shadow_rays, embree_hits, embree_any);
  own.shadow = time_rays(rec.shadow_rays, own_hits, own_any);

  json out;
  out["scene"] = scene_path;
  out["cpu"] = cpu_model();
  out["threads"] = 1;
  out["clock"] = "CPU time, 1 thread each";
  out["config"] = cfg.to_json();
  out["samples_per_pixel"] = cfg.samples_per_pixel();
  out["variant"] = st.variant;
  out["accel"] = std::string(accel_type_name(cfg.accel));
  out["rays"] = {{"camera", rec.camera_rays.size()},
                 {"bounce", rec.bounce_rays.size()},
                 {"shadow", rec.shadow_rays.size()},
                 {"total", rec.camera_rays.size() + rec.bounce_rays.size() + rec.shadow_rays.size()}};
  out["recorded_rays_equal_the_render"] = same_rays;
  out["render_seconds"] = render;
  out["render_wall_seconds"] = st.render_seconds;
  out["embree_seconds"] = e.to_json();
  out["tessera_trace_seconds"] = own.to_json();
  out["embree"] = {{"version", EmbreeTracer::version()},
                   {"layout", flat ? "flat" : "instanced"},
                   {"build_ms", embree.build_seconds() * 1e3}};
  out["hits"] = {{"embree", embree_hits}, {"tessera", own_hits}};
  out["ratio"] = e.total() > 0.0 ? render / e.total() : 0.0;
  out["traversal_share"] = render > 0.0 ? own.total() / render : 0.0;
  out["rest_share"] = render > 0.0 ? 1.0 - own.total() / render : 0.0;
  out["tessera_trace_vs_embree"] = e.total() > 0.0 ? own.total() / e.total() : 0.0;
  return out;
#endif
}

std::string limit_table(const json& j) {
  std::string out;
  const auto line = [&](const char* fmt, ...) {
    char buf[256];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    out += buf;
  };
  const json& c = j["config"];
  line("bench limit: %s, %dx%d, %llu spp, depth %d, 1 thread, accel %s (%s)\n", j["scene"].get<std::string>().c_str(),
       c["width"].get<int>(), c["height"].get<int>(), (unsigned long long)j["samples_per_pixel"].get<uint64_t>(),
       c["max_depth"].get<int>(),
       j["accel"].get<std::string>().c_str(), j["cpu"].get<std::string>().c_str());
  line("%-26s %12s %12s %12s %12s\n", "", "camera", "bounce", "shadow", "total");
  const json& r = j["rays"];
  line("%-26s %12llu %12llu %12llu %12llu\n", "rays", (unsigned long long)r["camera"].get<uint64_t>(),
       (unsigned long long)r["bounce"].get<uint64_t>(), (unsigned long long)r["shadow"].get<uint64_t>(),
       (unsigned long long)r["total"].get<uint64_t>());
  for (const auto& [label, key] : {std::pair{"Embree alone, s", "embree_seconds"}, std::pair{"Tessera accel alone, s", "tessera_trace_seconds"}}) {
    const json& s = j[key];
    line("%-26s %12.3f %12.3f %12.3f %12.3f\n", label, s["camera"].get<double>(), s["bounce"].get<double>(),
         s["shadow"].get<double>(), s["total"].get<double>());
  }
  const double render = j["render_seconds"];
  line("render                     %.3f s = %.2f x Embree's time for its rays\n", render, j["ratio"].get<double>());
  line("  traversal                %.3f s (%.0f%%): its rays through its own accel, %.2f x Embree's\n",
       j["tessera_trace_seconds"]["total"].get<double>(), 100.0 * j["traversal_share"].get<double>(),
       j["tessera_trace_vs_embree"].get<double>());
  line("  the rest                 %.3f s (%.0f%%): camera set-up, sampling, shading, light sampling, film\n",
       render * j["rest_share"].get<double>(), 100.0 * j["rest_share"].get<double>());
  if (!j["recorded_rays_equal_the_render"].get<bool>()) line("warning: the recorded rays differ in number from the render's\n");
  return out;
}

}  // namespace tessera::bench
