#pragma once
/// Unidirectional path tracing with next-event estimation (emissive
/// triangles, punctual lights, the environment) and MIS (power heuristic)
/// between BSDF and light sampling. Knows nothing of threads: it fills the film pixels of
/// one tile and counts.
///
/// The path loop is a template on the scene's feature set (render_variants.h):
/// the constructor compiles the scene into its features and picks the
/// cheapest compiled variant covering them; render_tile() runs it.
#include "accel/accel.h"
#include "accel/hit_filters.h"

#include <functional>
#include "lights/area_lights.h"
#include "render/camera_choice.h"
#include "render/film.h"
#include "lights/light_sampler.h"
#include "render/ray_recorder.h"
#include "render/render_config.h"
#include "render/render_variants.h"
#include "scene/scene.h"
#include "render/tile.h"
#include "accel/trace_counters.h"

namespace tessera {

struct Bsdf;
struct PathVertex;
struct PathBounce;
struct FirstHit;

class PathIntegrator {
 public:
  /// Lights: `lights` (the emissive triangles), the scene's punctual lights
  /// and `environment` (null: none; it must outlive the integrator), which
  /// camera rays see when `environment_visible`.
  /// Throws InputError when cfg.variant names a variant that lacks a feature the scene needs.
  PathIntegrator(const Scene& scene, const Accel& accel, const AreaLights& lights, const RenderConfig& cfg,
                 const EnvironmentLight* environment = nullptr, bool environment_visible = true);

  /// Renders samples [first_sample, first_sample + count) of every pixel in
  /// `tile`, adding them to the film. Each sample is a pure function of
  /// (seed, pixel, sample index), so tiles may run on any thread in any order.
  void render_tile(const Tile& tile, Film& film, TraceCounters& counters, uint64_t first_sample, uint64_t count) const;
  void render_tile(const Tile& tile, Film& film, TraceCounters& counters) const {
    render_tile(tile, film, counters, 0, uint64_t(cfg_.samples_per_pixel()));
  }
  /// Renders counts[i] more samples of each pixel i in `tile` (i row-major
  /// over the image), from the pixel's own next sample index
  /// (Film::samples_taken): a pixel's k-th sample is the same value whatever
  /// its neighbours took.
  void render_tile(const Tile& tile, Film& film, TraceCounters& counters, const uint32_t* counts) const;

  /// Traces the same paths as render_tile() but writes no film: every ray
  /// goes to `rec` (for `tessera bench traverse`). Compiled apart from the
  /// variants (path_integrator_record.cpp), so rendering pays nothing.
  void record_tile(const Tile& tile, RayRecorder& rec, TraceCounters& counters, uint64_t first_sample,
                   uint64_t count) const;

  [[nodiscard]] const SceneFeatures& features() const { return features_; }
  /// Index into kRenderVariants of the variant render_tile() runs.
  [[nodiscard]] size_t variant() const { return variant_; }
  [[nodiscard]] const LightSampler& lights() const { return lights_; }
  /// The camera cfg.camera chose (resolve_camera) and what that choice warned of.
  [[nodiscard]] const Camera& camera() const { return camera_; }
  [[nodiscard]] const std::vector<std::string>& camera_warnings() const { return camera_warnings_; }

 private:
  /// `rec` sees every ray traced (NoRayRecorder: compiled away); a
  /// recorder whose kRecords is true also leaves the film alone (null).
  /// `first` receives what the camera ray hit (its AOV values only when cfg.aovs asks).
  template <FeatureSet F, typename Sampler, typename Recorder>
  [[nodiscard]] vec3 radiance_path(Ray ray, Sampler& sampler, TraceCounters& c, Recorder& rec, FirstHit& first) const;

  // The steps of the path loop (path_integrator_impl.h), forced inline so
  // that each variant's loop compiles as one function.
  template <FeatureSet F>
  [[nodiscard, gnu::always_inline]] inline bool intersect(Ray& ray, SurfaceHit& hit, TraceCounters& c) const;
  template <FeatureSet F>
  [[nodiscard, gnu::always_inline]] inline bool occluded(const Ray& ray, TraceCounters& c) const;
  template <FeatureSet F>
  [[nodiscard, gnu::always_inline]] inline PathVertex make_vertex(const Ray& ray, const SurfaceHit& hit) const;
  template <FeatureSet F>
  [[nodiscard, gnu::always_inline]] inline float emission_mis_weight(const PathVertex& v, const Ray& ray,
                                                                     const SurfaceHit& hit,
                                                                     const PathBounce& prev) const;
  template <FeatureSet F, typename Sampler, typename Recorder>
  [[nodiscard, gnu::always_inline]] inline vec3 direct_lighting(Sampler& sampler, const PathVertex& v,
                                                                const Bsdf& bsdf, TraceCounters& c,
                                                                Recorder& rec) const;
  template <FeatureSet F>
  [[nodiscard, gnu::always_inline]] inline vec3 escaped_radiance(const Ray& ray, int depth, const PathBounce& prev) const;
  template <typename Sampler>
  [[nodiscard, gnu::always_inline]] inline bool russian_roulette(Sampler& sampler, int depth, vec3& beta) const;

  template <FeatureSet F, typename Sampler, typename Recorder>
  void render_tile_with(Sampler sampler, const Tile& tile, Film* film, TraceCounters& c, uint64_t first,
                        uint64_t count, const uint32_t* counts, Recorder& rec) const;

  const Scene& scene_;
  const Accel& accel_;
  LightSampler lights_;
  RenderConfig cfg_;
  float aspect_;
  std::vector<std::string> camera_warnings_;
  Camera camera_;
  float camera_tan_half_ = 0.0f;  ///< camera_.tan_half_yfov()
  AlphaTest alpha_;
  SceneFeatures features_;
  size_t variant_ = kFullVariant;
  bool environment_visible_ = true;
  std::vector<uint32_t> strata_;  ///< stratum_order() of the spp grid
  /// render_tile_with() bound to a sampler built once here: building one
  /// (Owen prefix tables, ~5 ms) per tile cost more than a small tile's
  /// samples, and a progressive render pays it every pass. Each tile copies
  /// the prototype (its tables are shared, read-only).
  std::function<void(const Tile&, Film&, TraceCounters&, uint64_t, uint64_t, const uint32_t*)> tile_fn_;
};

}  // namespace tessera
