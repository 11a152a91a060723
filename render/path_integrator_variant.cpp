/// One variant's instantiation of the path loop, for every sampler.
/// CMake compiles this file once per entry of kRenderVariants with
/// TESSERA_VARIANT set to its index (see render/CMakeLists.txt).
#include "render/path_integrator_impl.h"

#ifndef TESSERA_VARIANT
#error "compile with -DTESSERA_VARIANT=<index into kRenderVariants>"
#endif

namespace tessera {

static_assert(TESSERA_VARIANT < kRenderVariants.size());
inline constexpr FeatureSet kPathFeatures = kRenderVariants[TESSERA_VARIANT].features;

#define TESSERA_INSTANTIATE(S)                                                    \
  template void PathIntegrator::render_tile_with<kPathFeatures, S, NoRayRecorder>( \
      S, const Tile&, Film*, TraceCounters&, uint64_t, uint64_t, const uint32_t*, NoRayRecorder&) const;
TESSERA_FOR_EACH_SAMPLER(TESSERA_INSTANTIATE)
#undef TESSERA_INSTANTIATE

}  // namespace tessera
