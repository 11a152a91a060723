#include "bench/ray_set.h"

#include "accel/accel.h"
#include "lights/area_lights.h"
#include "render/path_integrator.h"
#include "scheduler/tile_order.h"

#include <fstream>
#include <stdexcept>

namespace tessera::bench {

std::string_view ray_kind_name(RayKind k) {
  switch (k) {
    case RayKind::Primary: return "primary";
    case RayKind::Bounce: return "bounce";
    case RayKind::Shadow: return "shadow";
  }
  return "?";
}

std::optional<RayKind> parse_ray_kind(std::string_view s) {
  if (s == "primary") return RayKind::Primary;
  if (s == "bounce") return RayKind::Bounce;
  if (s == "shadow") return RayKind::Shadow;
  return std::nullopt;
}

std::vector<RecordedRay> record_rays(const Scene& scene, const RenderConfig& cfg, RayKind kind, size_t count) {
  const Accel accel(scene, TlasMode::Auto, cfg.accel);
  const AreaLights lights(scene);
  const PathIntegrator integrator(scene, accel, lights, cfg);
  const std::vector<Tile> tiles = make_tiles(cfg.width, cfg.height, cfg.tile_size, cfg.tile_order);
  RayRecorder rec;
  rec.camera = kind == RayKind::Primary;
  rec.bounce = kind == RayKind::Bounce;
  rec.shadow = kind == RayKind::Shadow;
  std::vector<RecordedRay>& all =
      kind == RayKind::Primary ? rec.camera_rays : kind == RayKind::Bounce ? rec.bounce_rays : rec.shadow_rays;
  TraceCounters c;
  // A pass that yields no ray of this kind (no lights: no shadow rays) will
  // never yield one; give up after a few.
  for (uint64_t pass = 0; all.size() < count; ++pass) {
    const size_t before = all.size();
    for (const Tile& t : tiles) integrator.record_tile(t, rec, c, pass, 1);
    if (all.size() == before && pass >= 3)
      throw std::runtime_error("the scene produces no " + std::string(ray_kind_name(kind)) + " rays");
  }
  std::vector<RecordedRay> out(count);
  for (size_t i = 0; i < count; ++i) out[i] = all[size_t((unsigned __int128)i * all.size() / count)];
  return out;
}

void save_rays(const std::string& path, const std::vector<RecordedRay>& rays) {
  std::ofstream f(path, std::ios::binary);
  for (const RecordedRay& r : rays) {
    const float v[7] = {r.origin.x, r.origin.y, r.origin.z, r.direction.x, r.direction.y, r.direction.z, r.tmax};
    f.write(reinterpret_cast<const char*>(v), sizeof v);
  }
  if (!f) throw std::runtime_error(path + ": cannot write the ray set");
}

}  // namespace tessera::bench
