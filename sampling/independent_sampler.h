#pragma once
/// Independent (uniform random) sampler: plain Monte Carlo, the reference
/// that the low-discrepancy samplers must agree with in expectation.
#include "core/hash.h"
#include "core/math.h"
#include "core/pcg32.h"
#include "sampling/sampler_type.h"

#include <algorithm>
#include <cstdint>

namespace tessera {

/// Each pixel sample owns a PCG32 sequence; dimension d is its d-th output,
/// reached with advance(d), so every value is a pure function of (seed, pixel,
/// sample index, dimension) however samples are scheduled.
///  - stream      = hash(pixel.x, pixel.y, seed): one PCG stream per pixel;
///  - start state = mix_bits(stream ^ mix_bits(sample_index)): a bijection of
///    the sample index, so distinct samples start at distinct, scattered
///    points of the stream's 2^64 period. (pbrt advances by index * 65536
///    instead; that wraps for 64-bit indices and caps dimensions at 65536.)
/// As in the Halton sampler, dims 0 and 1 are the film offset (get_pixel2d)
/// and get1d()/get2d() start at dim 2.
class IndependentSampler {
 public:
  explicit IndependentSampler(const SamplerSetup& setup) : seed_(setup.seed) {}

  void start_pixel_sample(glm::ivec2 pixel, uint64_t sample_index, int dimension = 0) {
    const uint64_t stream = hash(pixel.x, pixel.y, seed_);
    origin_.seed(mix_bits(stream ^ mix_bits(sample_index)), stream);
    rng_ = origin_;
    rng_.advance(static_cast<uint64_t>(std::max(2, dimension)));
  }

  float get1d() { return rng_.next_float(); }

  glm::vec2 get2d() {
    const float u = rng_.next_float();  // separate statements: fixed order
    const float v = rng_.next_float();
    return {u, v};
  }

  /// Dims 0 and 1; does not consume dimensions.
  [[nodiscard]] glm::vec2 get_pixel2d() const {
    Pcg32 r = origin_;
    const float u = r.next_float();
    const float v = r.next_float();
    return {u, v};
  }

 private:
  uint64_t seed_ = 0;
  Pcg32 origin_;  // positioned at dimension 0 of the current pixel sample
  Pcg32 rng_;     // positioned at the next dimension get1d() returns
};

}  // namespace tessera
