/// PathIntegrator::record_tile(): the path loop instantiated with a
/// RayRecorder, for every variant and sampler, in a unit of its own so
/// the variants (path_integrator_variant.cpp) never see a recorder.
#include "core/denormals.h"
#include "render/path_integrator_impl.h"

namespace tessera {

void PathIntegrator::record_tile(const Tile& tile, RayRecorder& rec, TraceCounters& counters, uint64_t first_sample,
                                 uint64_t count) const {
  DenormalsOff denormals_off;
  const SamplerSetup setup{cfg_.sampler, cfg_.seed, cfg_.width, cfg_.height};
  with_sampler(setup, [&](auto& sampler) {
    with_variant(variant_, [&](auto fs) {
      render_tile_with<decltype(fs)::value>(sampler, tile, nullptr, counters, first_sample, count, nullptr, rec);
    });
  });
}

}  // namespace tessera
