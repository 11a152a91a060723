#pragma once
/// What sampling a BSDF returns, in the local shading frame.
#include "core/math.h"

namespace tessera {

struct BsdfSample {
  vec3 wi{0.0f};      ///< sampled incident direction (local, unit)
  vec3 weight{0.0f};  ///< f·|cos θi| / pdf: what the path throughput is multiplied by
  float pdf = 0.0f;   ///< solid-angle pdf; for a delta lobe its discrete selection probability
  bool delta = false;     ///< a perfectly specular lobe: light sampling cannot reach it, so no MIS
  bool transmit = false;  ///< wi lies on the far side of the surface
};

}  // namespace tessera
