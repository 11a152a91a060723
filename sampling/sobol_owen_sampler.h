#pragma once
/// Shuffled, scrambled, padded 4D Sobol (Burley 2020, "Practical Hash-based
/// Owen Scrambling", JCGT 9(4)).
///  - Dimensions come in groups of four: dimension d is component d % 4 of
///    a 4D Sobol point of group d / 4. Each group of each pixel sample has
///    its own seeds (padding), so groups are independent of each other and
///    unlimited in number; within a group the four components keep Sobol's
///    joint 4D stratification (dims 0,1 = the film offset, dims 2,3 = the
///    first get2d(), ...). A get2d() that straddles a group edge (a pair
///    starting at d % 4 == 3) takes its two values from two groups, each
///    still stratified on its own.
///  - Shuffled: the point index is the sample index Owen-scrambled with a
///    per-(pixel, seed, group) seed. A nested scramble maps every aligned
///    block of 2^m indices onto another one, so any aligned 2^m consecutive
///    samples of a pixel are still a Sobol (0,m,2)-net in each group's first
///    two dimensions, but pixels and groups no longer share one sequence.
///  - Scrambled: every component is Owen-scrambled by Burley's
///    Laine–Karras-style hash with its own seed: unbiased, stratification kept.
/// Sample indices are 64-bit. The matrices have 32 bits, so one pixel has
/// 2^32 distinct points; the index's high 32 bits are hashed into the seeds,
/// so samples i and i + 2^32 are differently randomized points (each block
/// of 2^32 samples is stratified, blocks are independent) and no index wraps.
/// Every value is a pure function of (seed, pixel, sample index, dimension);
/// the per-group state below is a cache of that function.
#include "sampling/base2_scramble.h"
#include "core/hash.h"
#include "core/math.h"
#include "sampling/sampler_type.h"
#include "sampling/sobol_matrices.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace tessera {

class SobolOwenSampler {
 public:
  explicit SobolOwenSampler(const SamplerSetup& setup) : seed_mix_(mix_bits(setup.seed ^ 0x2545f4914f6cdd1dULL)) {}

  void start_pixel_sample(glm::ivec2 pixel, uint64_t sample_index, int dimension = 0) {
    const uint64_t xy = (uint64_t{static_cast<uint32_t>(pixel.x)} << 32) | static_cast<uint32_t>(pixel.y);
    const uint64_t pixel_key = mix_bits(seed_mix_ ^ xy);  // a bijection of the pixel for a given seed
    sample_key_ = mix_bits(pixel_key + (sample_index >> 32) * 0x9e3779b97f4a7c15ULL);
    reversed_index_ = reverse_bits32(static_cast<uint32_t>(sample_index));
    dimension_ = std::max(2, dimension);  // dims 0/1 belong to get_pixel2d()
    // Group 0 holds the film offset, which every pixel sample needs first.
    next_group_ = -1;
    enter_group(0);
  }

  float get1d() { return sample_dimension(dimension_++); }

  glm::vec2 get2d() {
    const int d = dimension_;
    dimension_ += 2;
    const float u = sample_dimension(d);  // separate statements: fixed order
    const float v = sample_dimension(d + 1);
    return {u, v};
  }

  /// Dims 0 and 1: components 0, 1 of group 0. Does not consume dimensions.
  [[nodiscard]] glm::vec2 get_pixel2d() const {
    if (group_ == 0) return {values_[0], values_[1]};
    float v[4];
    compute_group(0, v);
    return {v[0], v[1]};
  }

  /// Value of dimension `dim` for the current pixel sample.
  [[nodiscard]] float sample_dimension(int dim) {
    const int group = dim >> 2;
    if (group != group_) [[unlikely]] enter_group(group);
    return values_[dim & 3];
  }

 private:
  /// Makes `group` current. Its values were usually computed ahead, when
  /// the previous group was entered: a path's next group is the next one,
  /// and computing it then keeps its ~100-cycle dependency chain off the
  /// integrator's critical path (it runs while the previous group's values
  /// are used). Costs one unused group per path.
  void enter_group(int group) {
    if (group == next_group_) {
      std::memcpy(values_, next_values_, sizeof(values_));
    } else {
      compute_group(group, values_);
    }
    group_ = group;
    compute_group(group + 1, next_values_);
    next_group_ = group + 1;
  }

  /// All four components of the group's point at once (4-lane vector code:
  /// one table load per index byte, one hash, one reversal).
  void compute_group(int group, float* out) const {
    // Three independent hashes (not a chain: their latencies overlap).
    const uint64_t g = static_cast<uint64_t>(group) * 0xd1b54a32d192ed03ULL;
    const uint64_t k0 = mix_bits(sample_key_ ^ (g + 0x8bb84b93962eacc9ULL));
    const uint64_t k1 = mix_bits(sample_key_ ^ (g + 0x4b33a62ed433d4a3ULL));
    const uint64_t k2 = mix_bits(sample_key_ ^ (g + 0x4d5a2da51de1aa47ULL));
    // reverse(shuffled index) = LK(reverse(index)): the shuffle, in the reversed domain.
    const uint32_t r = laine_karras_permutation(reversed_index_, static_cast<uint32_t>(k0 >> 32));
    const auto& t = kSobolReversedTables4;
    U32x4 x, part;
    std::memcpy(&x, t[0][r & 0xFFu].data(), 16);
    std::memcpy(&part, t[1][(r >> 8) & 0xFFu].data(), 16);
    x ^= part;
    std::memcpy(&part, t[2][(r >> 16) & 0xFFu].data(), 16);
    x ^= part;
    std::memcpy(&part, t[3][r >> 24].data(), 16);
    x ^= part;
    const U32x4 seeds = {static_cast<uint32_t>(k1), static_cast<uint32_t>(k1 >> 32), static_cast<uint32_t>(k2),
                         static_cast<uint32_t>(k2 >> 32)};
    x = laine_karras_permutation(x, seeds);
    x = reverse_bits32(x);
    const auto f = fraction_to_float(x);
    std::memcpy(out, &f, 16);
  }

  uint64_t seed_mix_ = 0;
  uint64_t sample_key_ = 0;      // (seed, pixel, high index bits)
  uint32_t reversed_index_ = 0;  // reverse_bits32(low 32 index bits)
  int dimension_ = 2;
  int group_ = -1;               // group whose values are cached below
  int next_group_ = -1;          // group computed ahead
  float values_[4] = {0, 0, 0, 0};
  float next_values_[4] = {0, 0, 0, 0};
};

}  // namespace tessera
