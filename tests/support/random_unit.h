#pragma once
/// Random directions for the ray tests.
#include "core/math.h"

#include <random>

namespace tessera::test {

/// A uniformly distributed unit vector (a normalised Gaussian triple).
inline vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<float> n;
  for (;;) {
    const vec3 v(n(rng), n(rng), n(rng));
    const float l = glm::length(v);
    if (l > 1e-3f) return v / l;
  }
}

}  // namespace tessera::test
