/// One render path's instantiation of the path loop, for every sampler.
/// CMake compiles this file once per entry of kRenderPaths with
/// TESSERA_RENDER_PATH set to its index (see core/CMakeLists.txt).
#include "path_integrator_impl.h"

#ifndef TESSERA_RENDER_PATH
#error "compile with -DTESSERA_RENDER_PATH=<index into kRenderPaths>"
#endif

namespace tessera {

static_assert(TESSERA_RENDER_PATH < kRenderPaths.size());
inline constexpr FeatureSet kPathFeatures = kRenderPaths[TESSERA_RENDER_PATH].features;

#define TESSERA_INSTANTIATE(S)                                                                          \
  template void PathIntegrator::render_tile_with<kPathFeatures, S, NoRayRecorder>(                       \
      S, const Tile&, Film*, TraceCounters&, uint64_t, uint64_t, NoRayRecorder&) const;                  \
  template vec3 PathIntegrator::radiance_path<kPathFeatures, S, NoRayRecorder>(Ray, S&, TraceCounters&,  \
                                                                             NoRayRecorder&) const;
TESSERA_FOR_EACH_SAMPLER(TESSERA_INSTANTIATE)
#undef TESSERA_INSTANTIATE

}  // namespace tessera
