// Cases that render cornell-bunny variants: placement far from the origin and
// at extreme scales, axis-parallel primary rays, degenerate input, extreme
// camera positions.
#include "accel/accel.h"
#include "scheduler/arena_pool.h"
#include "core/denormals.h"
#include "render/camera_choice.h"
#include "scheduler/render_scene.h"
#include "lab/stability_cases.h"
#include "lab/stability_format.h"
#include "lab/stability_scenes.h"

#include <chrono>
#include <cstring>

namespace tessera::stability {
namespace {

ArenaPool& pool() {
  static ArenaPool p;
  return p;
}

bool films_identical(const Film& a, const Film& b) {
  if (a.width() != b.width() || a.height() != b.height()) return false;
  const auto& pa = a.pixels();
  const auto& pb = b.pixels();
  for (size_t i = 0; i < pa.size(); ++i) {
    if (pa[i].n != pb[i].n || std::memcmp(pa[i].sum, pb[i].sum, sizeof pa[i].sum) != 0) return false;
  }
  return true;
}

bool film_finite(const Film& f) {
  for (const FilmPixel& p : f.pixels())
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(p.sum[c]) || !std::isfinite(p.sum_sq[c])) return false;
  return true;
}

/// Primary rays only: box tests per ray and seconds, the "no stall" measure.
struct PrimaryCost {
  double box_tests_per_ray = 0.0;
  double seconds = 0.0;
};

PrimaryCost primary_cost(const Scene& scene, int size) {
  const DenormalsOff ftz;
  const Accel accel(scene, TlasMode::Off);
  TraceCounters c;
  const auto t0 = std::chrono::steady_clock::now();
  uint64_t rays = 0;
  std::vector<std::string> warnings;
  const Camera camera = resolve_camera(scene, CameraSpec{}, 1.0f, warnings);
  for (int rep = 0; rep < 4; ++rep) {
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        Ray ray = camera.generate_ray((float(x) + 0.5f) / float(size), (float(y) + 0.5f) / float(size), 1.0f);
        SurfaceHit hit;
        (void)accel.intersect(ray, hit, c);
        ++rays;
      }
    }
  }
  PrimaryCost pc;
  pc.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  pc.box_tests_per_ray = double(c.box_tests) / double(rays);
  return pc;
}

Scene load_cornell(const CornellSettings& s, const LoadOptions& opt = {}) { return cornell_bunny(s.scene_dir, opt); }

}  // namespace

RenderOutcome render(const Scene& scene, const RenderConfig& cfg) {
  RenderResult r = render_scene(pool(), scene, cfg);
  RenderOutcome o;
  o.mean = r.film.mean_rgb();
  o.luminance = luminance(vec3(o.mean));
  o.film = std::move(r.film);
  o.stats = std::move(r.stats);
  return o;
}

double rel_diff(double a, double b) { return b != 0.0 ? std::abs(a - b) / std::abs(b) : std::abs(a); }

RenderConfig CornellSettings::config() const {
  RenderConfig cfg;
  cfg.width = size;
  cfg.height = size;
  cfg.spp = {spp, spp};
  cfg.max_depth = max_depth;
  cfg.threads = threads;
  cfg.tile_size = 16;
  return cfg;
}

CornellBase cornell_base(const CornellSettings& s) {
  CornellBase b;
  b.settings = s;
  b.outcome = render(load_cornell(s), s.config());
  return b;
}

namespace {

/// cornell-bunny with every root node under `placement`, loaded with `opt`
/// and rendered as the base was: its mean against the base's.
PlacementResult placed_cornell(const CornellBase& base, const dmat4& placement, const LoadOptions& opt) {
  GltfDocument doc = cornell_bunny_document(base.settings.scene_dir);
  doc.wrap_roots(placement);
  const RenderOutcome o = render(doc.load(opt), base.settings.config());
  PlacementResult r;
  r.rebased = opt.rebase;
  r.mean = o.luminance;
  r.base = base.outcome.luminance;
  r.diff = rel_diff(r.mean, r.base);
  r.nonfinite = o.nonfinite();
  return r;
}

}  // namespace

PlacementResult translated_cornell(const CornellBase& base, double f, bool rebase) {
  LoadOptions opt;
  opt.rebase = rebase;
  PlacementResult r = placed_cornell(base, glm::translate(dmat4(1.0), dvec3(f)), opt);
  r.what = "cornell-bunny translated by " + sci(f) + (rebase ? "" : " (rebase off)");
  r.factor = f;
  return r;
}

PlacementResult scaled_cornell(const CornellBase& base, double f) {
  PlacementResult r = placed_cornell(base, glm::scale(dmat4(1.0), dvec3(f)), LoadOptions{});
  r.what = "cornell-bunny scaled by " + sci(f);
  r.factor = f;
  return r;
}

Row PlacementResult::row() const {
  return {what, "mean within " + pct(tolerance, 0) + " of the original, 0 non-finite",
          "mean " + num(mean) + " vs " + num(base) + ": " + pct(diff, 3) + " off, " + count(nonfinite) + " non-finite",
          pass()};
}

OrthoResult orthographic_cornell(const CornellSettings& s) {
  Scene axis = load_cornell(s);
  Scene tilted = axis;
  set_camera(axis, vec3(0.0f, 0.0f, 3.5f), 0.0f, 0.0f, 1.0f);
  set_camera(tilted, vec3(0.0f, 0.0f, 3.5f), 1e-4f, 1e-4f, 1.0f);
  const RenderConfig cfg = s.config();
  const RenderOutcome a = render(axis, cfg);
  const RenderOutcome b = render(tilted, cfg);
  const PrimaryCost pa = primary_cost(axis, 128);
  const PrimaryCost pb = primary_cost(tilted, 128);
  OrthoResult r;
  r.mean = a.luminance;
  r.twin_mean = b.luminance;
  r.diff = rel_diff(a.luminance, b.luminance);
  r.nonfinite = a.nonfinite() + b.nonfinite();
  r.box_tests_per_ray = pa.box_tests_per_ray;
  r.twin_box_tests_per_ray = pb.box_tests_per_ray;
  r.seconds = pa.seconds;
  r.twin_seconds = pb.seconds;
  return r;
}

Row OrthoResult::row() const {
  return {"orthographic camera looking down −z (every primary ray axis-parallel)",
          "mean within 1% of a 1e-4 rad tilted twin, no stall (box tests/ray ≤ 1.25× the twin's)",
          "mean " + num(mean) + " vs " + num(twin_mean) + " (" + pct(diff, 3) + "); primary rays: " +
              num(box_tests_per_ray, 3) + " vs " + num(twin_box_tests_per_ray, 3) + " box tests/ray, " +
              num(seconds / std::max(twin_seconds, 1e-9), 3) + "× the twin's time",
          pass()};
}

DegenerateResult degenerate_cornell(const CornellBase& base) {
  const CornellSettings& s = base.settings;
  GltfDocument doc = cornell_bunny_document(s.scene_dir);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  // In front of the bunny, in view of the camera at z = 3.5.
  const std::vector<vec3> p = {{-0.4f, 0.1f, 0.5f}, {0.4f, 0.1f, 0.5f},  {0.0f, 0.1f, 0.5f},  // collinear (x axis)
                               {-0.2f, -0.2f, 0.4f}, {0.2f, 0.2f, 0.4f}, {0.0f, 0.0f, 0.4f},  // collinear (diagonal)
                               {nan, 0.0f, 0.5f},    {inf, 0.3f, 0.5f},  {0.0f, -inf, 0.5f}};
  const std::vector<uint32_t> idx = {0, 1, 2,  3, 4, 5,  0, 0, 1,  4, 4, 4,  6, 0, 1,  7, 3, 4,  1, 2, 8};
  doc.add_mesh(p, idx, 0, "degenerate");
  DegenerateResult r;
  r.injected = idx.size() / 3;
  const Scene dirty = doc.load();
  r.dropped = dirty.dropped_triangles;
  for (const std::string& w : dirty.warnings) r.warned |= w.find("degenerate") != std::string::npos;
  const RenderOutcome o = render(dirty, s.config());
  r.identical = films_identical(o.film, base.outcome.film);
  r.nonfinite = o.nonfinite();

  // The same finite degenerates handed to the BVH directly (past the loader),
  // inside the bunny's mesh: they must never be hit.
  Scene raw = load_cornell(s);
  const int bunny = instance_named(raw, "bunny");
  if (bunny >= 0) {
    Instance& inst = raw.instances[size_t(bunny)];
    Mesh& m = raw.meshes[inst.mesh];
    const mat4 to_obj = inst.to_object;
    const uint32_t first = uint32_t(m.positions.size());
    for (int k = 0; k < 6; ++k) m.positions.push_back(vec3(to_obj * vec4(p[size_t(k)], 1.0f)));
    const uint32_t mat = m.triangle_material[0];
    for (size_t k = 0; k + 2 < 12; k += 3) {
      m.triangles.emplace_back(first + idx[k], first + idx[k + 1], first + idx[k + 2]);
      m.triangle_material.push_back(mat);
    }
    inst.world_bounds = m.bounds().transformed(inst.to_world);
    const RenderOutcome o2 = render(raw, s.config());
    r.raw_identical = films_identical(o2.film, base.outcome.film);
    r.nonfinite += o2.nonfinite();
  }
  return r;
}

Row DegenerateResult::row() const {
  return {"degenerate triangles injected in view (zero-area, collinear, repeated-vertex, NaN, Inf)",
          "dropped at load with a warning; image equal to the clean scene's",
          count(dropped) + "/" + count(injected) + " dropped" + (warned ? ", warned" : ", no warning") + "; image " +
              (identical ? "bit-identical" : "DIFFERENT") + "; finite degenerates given to the BVH directly: image " +
              (raw_identical ? "bit-identical" : "DIFFERENT"),
          pass()};
}

CameraResult camera_inside_mesh(const CornellSettings& s) {
  Scene scene = load_cornell(s);
  const int bunny = instance_named(scene, "bunny");
  const vec3 c = bunny >= 0 ? scene.instances[size_t(bunny)].world_bounds.center() : vec3(0.0f);
  set_camera(scene, c, 0.0f, 0.0f);
  // Every path stays inside (the bunny's scan has small holes): keep it short.
  CornellSettings small = s;
  small.size = std::min(s.size, 24);
  small.spp = std::min(s.spp, 2);
  const RenderOutcome o = render(scene, small.config());
  CameraResult r;
  r.what = "camera inside the bunny";
  r.mean = o.luminance;
  r.nonfinite = o.nonfinite();
  r.finite = film_finite(o.film);
  return r;
}

CameraResult camera_far_away(const CornellSettings& s, double distance) {
  Scene far = load_cornell(s);
  Scene ortho = far;
  const float half = 1.2f;  // half height of the view at the box
  set_camera(far, vec3(0.0f, 0.0f, float(distance)), 0.0f, 0.0f, 0.0f, float(2.0 * std::atan(half / distance)));
  set_camera(ortho, vec3(0.0f, 0.0f, 3.5f), 0.0f, 0.0f, half);
  const RenderOutcome o = render(far, s.config());
  const RenderOutcome ref = render(ortho, s.config());
  CameraResult r;
  r.what = "camera " + sci(distance) + " away (narrow field of view)";
  r.mean = o.luminance;
  r.reference = ref.luminance;
  r.nonfinite = o.nonfinite();
  r.finite = film_finite(o.film);
  return r;
}

Row CameraResult::row() const {
  std::string fig = std::string(finite ? "finite image" : "NON-FINITE pixels") + ", " + count(nonfinite) +
                    " non-finite samples, mean " + num(mean);
  if (reference >= 0.0) fig += " (orthographic view of the same: " + num(reference) + ", " + pct(rel_diff(mean, reference), 2) + " off)";
  return {what, "no crash, finite image", fig, pass()};
}

}  // namespace tessera::stability
