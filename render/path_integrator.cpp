#include "render/path_integrator.h"

#include "core/denormals.h"
#include "render/stratum_order.h"
#include "sampling/sampler.h"

namespace tessera {
namespace {

float scene_radius(const Scene& scene) {
  const AABB b = scene.world_bounds();
  return b.empty() ? 1.0f : std::max(1e-6f, 0.5f * glm::length(b.extent()));
}

std::string feature_list(FeatureSet f) {
  std::string s;
  for (int i = 0; i < feat::kCount; ++i)
    if (f & (1u << i)) s += (s.empty() ? "" : ", ") + std::string(feature_name(1u << i));
  return s;
}

}  // namespace

PathIntegrator::PathIntegrator(const Scene& scene, const Accel& accel, const AreaLights& lights, const RenderConfig& cfg,
                               const EnvironmentLight* environment, bool environment_visible)
    : scene_(scene),
      accel_(accel),
      lights_(lights, scene.punctual_lights, scene_radius(scene), environment),
      cfg_(cfg),
      aspect_(float(cfg.width) / float(cfg.height)),
      camera_(resolve_camera(scene, cfg.camera, aspect_, camera_warnings_)),
      camera_tan_half_(camera_.tan_half_yfov()),
      alpha_{&scene} {
  features_ = scene_features(scene, lights_, accel);
  const FeatureSet needed = features_.used & feat::kCompiledBits;
  environment_visible_ = environment_visible;
  variant_ = choose_variant(needed);
  if (cfg.variant != "auto") {
    size_t i = 0;
    while (i < kRenderVariants.size() && cfg.variant != kRenderVariants[i].name) ++i;
    if (i == kRenderVariants.size())
      throw InputError(InputError::Kind::Invalid, "config.variant", "unknown variant '" + cfg.variant + "'");
    const FeatureSet missing = needed & ~kRenderVariants[i].features;
    if (missing)
      throw InputError(InputError::Kind::Invalid, "config.variant",
                       "variant '" + cfg.variant + "' lacks what the scene needs: " + feature_list(missing));
    variant_ = i;
  }
  const SamplerSetup setup{cfg_.sampler, cfg_.seed, cfg_.width, cfg_.height};
  with_sampler(setup, [&](auto& prototype) {
    tile_fn_ = [this, prototype](const Tile& tile, Film& film, TraceCounters& c, uint64_t first, uint64_t count,
                                 const uint32_t* counts) {
      NoRayRecorder none;
      with_variant(variant_, [&](auto fs) {
        render_tile_with<decltype(fs)::value>(prototype, tile, &film, c, first, count, counts, none);
      });
    };
  });
  strata_ = stratum_order(cfg_.spp[0], cfg_.spp[1]);
}

void PathIntegrator::render_tile(const Tile& tile, Film& film, TraceCounters& counters, uint64_t first_sample,
                                 uint64_t count) const {
  DenormalsOff denormals_off;
  tile_fn_(tile, film, counters, first_sample, count, nullptr);
}

void PathIntegrator::render_tile(const Tile& tile, Film& film, TraceCounters& counters, const uint32_t* counts) const {
  DenormalsOff denormals_off;
  tile_fn_(tile, film, counters, 0, 0, counts);
}

// The path loop of each variant is compiled in its own translation unit
// (path_integrator_variant.cpp, once per variant): one unit holding all of them
// exhausts the compiler's inlining budget and leaves the traversal's slab
// test and triangle test as calls in the cheap paths.
static_assert(kRenderVariants.size() == TESSERA_VARIANT_COUNT, "render/CMakeLists.txt compiles one unit per variant");

}  // namespace tessera
