#pragma once
/// pbrt-v4's exact Owen scramble of the Halton sequence (pbrt-v4
/// OwenScrambledRadicalInverse), kept as the reference for the product's fast
/// halton-owen (sampling/owen_scrambling.h: the same mean and variance, not
/// the same bits): the tests compare their spread over seeds, and
/// `tessera bench sampler` times both. It is not a config choice.
#include "core/hash.h"
#include "core/math.h"
#include "sampling/halton_sampler.h"
#include "sampling/primes.h"
#include "sampling/radical_inverse.h"
#include "sampling/sampler.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>

namespace tessera {

/// Per-dimension hash of the Owen scramble: pbrt-v4's MixBits(1 + (dim << 4)),
/// xor the mixed seed. mix_bits(0) == 0, so seed 0 reproduces pbrt exactly.
[[nodiscard]] constexpr uint32_t owen_dimension_hash(int dim, uint64_t seed_mix) {
  return static_cast<uint32_t>(mix_bits(1 + (static_cast<uint64_t>(dim) << 4)) ^ seed_mix);
}

namespace detail {

/// The digit loop of owen_scrambled_radical_inverse() from a given state:
/// `reversed` holds the output digits so far, `inv_base_m` is base^-(their
/// count) and `a` the input digits not consumed yet.
[[nodiscard]] inline float owen_scramble_remaining_digits(const FastDivisor& div, uint64_t a, uint32_t hash,
                                                          uint64_t reversed, float inv_base_m) {
  const float inv_base = 1.0f / static_cast<float>(div.d);
  while (1.0f - inv_base_m < 1.0f) {
    uint64_t next = 0;
    uint32_t digit = 0;
    if (a != 0) div.div_mod(a, next, digit);
    const auto digit_hash = static_cast<uint32_t>(mix_bits(hash ^ reversed));
    digit = permutation_element_with(digit, div.d, digit_hash, [&div](uint32_t x) { return div.mod(x); });
    reversed = reversed * div.d + digit;
    inv_base_m *= inv_base;
    a = next;
  }
  return std::min(inv_base_m * static_cast<float>(reversed), kOneMinusEpsilon);
}

}  // namespace detail

/// Owen-scrambled radical inverse (pbrt-v4 OwenScrambledRadicalInverse): the
/// permutation applied to each digit is hashed from `hash` and all more
/// significant output digits, i.e. a nested uniform scramble, which is
/// unbiased and keeps the sequence's stratification. Like pbrt it loops over
/// the digits a float resolves (until base^-k < 2^-24: 25 digits in base 2,
/// 11 in base 5, 2 for the largest primes), not over all digits of the
/// 64-bit index: deeper output digits cannot change the float. Digits above
/// the index's top digit are 0 (no division) but still scrambled, as they
/// must be. This is the reference; the sampler uses the equivalent
/// table-accelerated version below where it can.
[[nodiscard]] inline float owen_scrambled_radical_inverse(int base_index, uint64_t a, uint32_t hash) {
  return detail::owen_scramble_remaining_digits(kPrimeDivisors[base_index], a, hash, 0, 1.0f);
}

/// The first L output digits of an Owen scramble depend only on the first L
/// input digits, so for each dimension they can be tabulated: entry x (the
/// index's low L digits) holds `reversed` after L steps of the loop above.
/// One lookup then replaces L serial hash + permutation steps (~30 ns each),
/// with bit-identical results. Tables cover dims [2, kDims) with at most
/// kMaxEntries entries each (~0.5 MB and ~4 ms to build per seed).
class OwenPrefixTable {
 public:
  static constexpr int kDims = 128;
  static constexpr uint32_t kMaxEntries = 1u << 14;

  struct Prefix {
    const uint16_t* reversed = nullptr;  // base^levels entries
    FastDivisor size;                    // base^levels
    float inv_base_m = 1.0f;             // base^-levels, computed as the loop does
    int levels = 0;
  };

  explicit OwenPrefixTable(uint64_t seed_mix);
  /// Cached like DigitPermutationTable::shared(): building takes milliseconds,
  /// and samplers may be constructed once per tile.
  [[nodiscard]] static std::shared_ptr<const OwenPrefixTable> shared(uint64_t seed_mix);
  OwenPrefixTable(const OwenPrefixTable&) = delete;
  OwenPrefixTable& operator=(const OwenPrefixTable&) = delete;

  /// nullptr when `dim` has no table.
  [[nodiscard]] const Prefix* prefix(int dim) const {
    return (dim >= 2 && dim < kDims && prefixes_[dim].levels > 0) ? &prefixes_[dim] : nullptr;
  }

 private:
  std::array<Prefix, kDims> prefixes_{};
  std::unique_ptr<uint16_t[]> storage_;
};

/// owen_scrambled_radical_inverse() with its first prefix.levels digits taken
/// from the table (prefix must come from a table built for the same hash).
[[nodiscard]] inline float owen_scrambled_radical_inverse(int base_index, uint64_t a, uint32_t hash,
                                                          const OwenPrefixTable::Prefix& prefix) {
  uint64_t next;
  uint32_t low_digits;
  prefix.size.div_mod(a, next, low_digits);
  return detail::owen_scramble_remaining_digits(kPrimeDivisors[base_index], next, hash, prefix.reversed[low_digits],
                                                prefix.inv_base_m);
}

/// The Halton sampler with pbrt-v4's exact Owen scramble in dimensions >= 2:
/// the film mapping, the pixel offset (dims 0, 1) and the hashed values past
/// the prime table are HaltonNoneSampler's, as in every Halton sampler.
class HaltonOwenPbrtSampler {
 public:
  explicit HaltonOwenPbrtSampler(const SamplerSetup& setup)
      : halton_(setup), seed_mix_(mix_bits(setup.seed)), prefixes_(OwenPrefixTable::shared(seed_mix_)) {}

  void start_pixel_sample(glm::ivec2 pixel, uint64_t sample_index, int dimension = 0) {
    halton_.start_pixel_sample(pixel, sample_index, dimension);
    dimension_ = std::max(2, dimension);  // dims 0/1 belong to get_pixel2d()
  }

  float get1d() { return sample_dimension(dimension_++); }

  glm::vec2 get2d() {
    const int d = dimension_;
    dimension_ += 2;
    return {sample_dimension(d), sample_dimension(d + 1)};
  }

  [[nodiscard]] glm::vec2 get_pixel2d() const { return halton_.get_pixel2d(); }
  [[nodiscard]] uint64_t halton_index() const { return halton_.halton_index(); }

  /// Value of dimension `dim` (>= 2) for the current pixel sample.
  [[nodiscard]] float sample_dimension(int dim) const {
    if (dim >= kPrimeTableSize) [[unlikely]] return halton_.sample_dimension(dim);
    const uint32_t h = owen_dimension_hash(dim, seed_mix_);
    if (const OwenPrefixTable::Prefix* prefix = prefixes_->prefix(dim))
      return owen_scrambled_radical_inverse(dim, halton_.halton_index(), h, *prefix);
    return owen_scrambled_radical_inverse(dim, halton_.halton_index(), h);
  }

 private:
  HaltonNoneSampler halton_;
  uint64_t seed_mix_ = 0;
  std::shared_ptr<const OwenPrefixTable> prefixes_;
  int dimension_ = 2;
};
static_assert(PixelSampler<HaltonOwenPbrtSampler>);

}  // namespace tessera
