#pragma once
#include <cstdint>

namespace tessera {

/// What a closest-hit query returns: enough to reconstruct the surface point
/// exactly (from barycentrics on the original vertices), nothing more.
struct SurfaceHit {
  float t = 0.0f;
  float b1 = 0.0f, b2 = 0.0f;
  uint32_t instance = 0;
  uint32_t prim = 0;  ///< triangle index in the instance's mesh
};

}  // namespace tessera
