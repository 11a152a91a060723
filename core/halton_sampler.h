#pragma once
/// Halton sampler with pbrt-v4's semantics (pbrt-v4 src/pbrt/samplers.h/.cpp,
/// util/lowdiscrepancy.h): one global Halton sequence is spread over the film
/// so that each pixel gets its own well-stratified subsequence, and dimensions
/// d >= 2 use prime base kPrimes[d] with an optional randomization.
#include "hash.h"
#include "math.h"
#include "primes.h"
#include "sampler_setup.h"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

namespace tessera {

enum class HaltonRandomization { None, PermuteDigits, Owen };

// ---------------------------------------------------------------------------
// Radical inverses
// ---------------------------------------------------------------------------

/// Mirrors the digits of `a` in base `base` about the radix point, for a
/// compile-time base (the division becomes a multiply). Same arithmetic as
/// radical_inverse() below, so both give bit-identical results.
template <int base>
[[nodiscard]] inline float radical_inverse_fixed(uint64_t a) {
  static_assert(base >= 2);
  if constexpr (base == 2) {
    // The base-2 digits are the bits: mirroring them is a bit reversal.
    uint64_t v = a;
    v = ((v >> 1) & 0x5555555555555555ULL) | ((v & 0x5555555555555555ULL) << 1);
    v = ((v >> 2) & 0x3333333333333333ULL) | ((v & 0x3333333333333333ULL) << 2);
    v = ((v >> 4) & 0x0F0F0F0F0F0F0F0FULL) | ((v & 0x0F0F0F0F0F0F0F0FULL) << 4);
    v = ((v >> 8) & 0x00FF00FF00FF00FFULL) | ((v & 0x00FF00FF00FF00FFULL) << 8);
    v = ((v >> 16) & 0x0000FFFF0000FFFFULL) | ((v & 0x0000FFFF0000FFFFULL) << 16);
    v = (v >> 32) | (v << 32);
    return std::min(static_cast<float>(v) * 0x1p-64f, kOneMinusEpsilon);
  } else {
    constexpr float inv_base = 1.0f / static_cast<float>(base);
    float inv_base_n = 1.0f;
    uint64_t reversed = 0;
    // Stop before `reversed` (< base^k after k digits) could overflow 64 bits;
    // only indices above ~2^64/base reach it, and the dropped digits lie far
    // below float precision.
    constexpr float kMinInvBaseN = static_cast<float>(base) * 0x1p-63f;
    while (a != 0 && inv_base_n >= kMinInvBaseN) {
      const uint64_t next = a / base;
      const uint64_t digit = a - next * base;
      reversed = reversed * base + digit;
      inv_base_n *= inv_base;
      a = next;
    }
    return std::min(static_cast<float>(reversed) * inv_base_n, kOneMinusEpsilon);
  }
}

/// Radical inverse of `a` in base kPrimes[base_index]: the Halton sequence's
/// coordinate `base_index` (pbrt-v4 RadicalInverse; loops while a > 0, so the
/// full 64-bit index is used).
[[nodiscard]] inline float radical_inverse(int base_index, uint64_t a) {
  if (base_index == 0) return radical_inverse_fixed<2>(a);
  const int ibase = kPrimes[base_index];
  const auto base = static_cast<uint64_t>(ibase);
  const float inv_base = 1.0f / static_cast<float>(ibase);
  const float min_inv_base_n = static_cast<float>(ibase) * 0x1p-63f;  // overflow guard, see above
  float inv_base_n = 1.0f;
  uint64_t reversed = 0;
  while (a != 0 && inv_base_n >= min_inv_base_n) {
    const uint64_t next = a / base;
    const uint64_t digit = a - next * base;
    reversed = reversed * base + digit;
    inv_base_n *= inv_base;
    a = next;
  }
  return std::min(static_cast<float>(reversed) * inv_base_n, kOneMinusEpsilon);
}

/// Inverse of the radical inverse restricted to n_digits digits: the integer
/// whose n_digits-digit reversal is `inverse` (pbrt-v4 InverseRadicalInverse).
[[nodiscard]] constexpr uint64_t inverse_radical_inverse(uint64_t inverse, int base, int n_digits) {
  uint64_t index = 0;
  for (int i = 0; i < n_digits; ++i) {
    const uint64_t digit = inverse % static_cast<uint64_t>(base);
    inverse /= static_cast<uint64_t>(base);
    index = index * static_cast<uint64_t>(base) + digit;
  }
  return index;
}

/// Quotient and remainder of a / base; 64-bit division is several times
/// slower than 32-bit on most x86 cores, and sample indices usually fit.
inline void div_mod_digit(uint64_t a, uint32_t base, uint64_t& next, uint32_t& digit) {
  if (a <= 0xFFFFFFFFu) {
    const auto a32 = static_cast<uint32_t>(a);
    const uint32_t q = a32 / base;
    next = q;
    digit = a32 - q * base;
  } else {
    next = a / base;
    digit = static_cast<uint32_t>(a - next * base);
  }
}

/// Random digit permutations for every prime base (pbrt-v4 DigitPermutation /
/// ComputeRadicalInversePermutations): for base b, one permutation of
/// {0..b-1} per digit position, for as many digits as a float resolves.
/// Built once per seed and shared read-only by all sampler copies.
class DigitPermutationTable {
 public:
  explicit DigitPermutationTable(uint64_t seed);

  /// The permutations of base kPrimes[base_index], digit-major:
  /// element [digit_index * base + digit_value].
  [[nodiscard]] const uint16_t* permutations(int base_index) const {
    return data_.data() + offsets_[base_index];
  }
  [[nodiscard]] int n_digits(int base_index) const { return n_digits_[base_index]; }
  [[nodiscard]] size_t size_bytes() const { return data_.size() * sizeof(uint16_t); }

 private:
  std::vector<uint16_t> data_;
  uint32_t offsets_[kPrimeTableSize];
  uint8_t n_digits_[kPrimeTableSize];
};

/// Number of base-`base` digits a float can resolve: pbrt's loop condition
/// `1 - (base - 1) * invBaseM < 1`, shared by the table and the scrambler.
[[nodiscard]] int scrambled_digit_count(int base);

/// Radical inverse with every digit position (including the zeros above the
/// index's top digit) sent through its own permutation (pbrt-v4
/// ScrambledRadicalInverse). A bijection per digit keeps all elementary
/// intervals intact, so stratification survives.
[[nodiscard]] inline float scrambled_radical_inverse(int base_index, uint64_t a,
                                                     const DigitPermutationTable& table) {
  const int ibase = kPrimes[base_index];
  const auto base = static_cast<uint32_t>(ibase);
  const uint16_t* perm = table.permutations(base_index);
  const int n_digits = table.n_digits(base_index);
  const float inv_base = 1.0f / static_cast<float>(ibase);
  float inv_base_m = 1.0f;
  uint64_t reversed = 0;
  for (int digit_index = 0; digit_index < n_digits; ++digit_index) {
    uint64_t next = 0;
    uint32_t digit = 0;
    if (a != 0) div_mod_digit(a, base, next, digit);  // past the top digit every digit is 0
    reversed = reversed * base + perm[digit_index * ibase + static_cast<int>(digit)];
    inv_base_m *= inv_base;
    a = next;
  }
  return std::min(inv_base_m * static_cast<float>(reversed), kOneMinusEpsilon);
}

/// Owen-scrambled radical inverse (pbrt-v4 OwenScrambledRadicalInverse): the
/// permutation of each digit is hashed from `hash` and all more significant
/// output digits, i.e. a nested uniform scramble, which is unbiased and keeps
/// the sequence's stratification. Like pbrt it loops over the digits a float
/// resolves (until base^-k < 2^-24: 25 digits in base 2, 11 in base 5, 3 for
/// the largest primes), not over all digits of the 64-bit index: deeper output
/// digits cannot change the float. Digits above the index's top digit are 0
/// (no division needed) but are still scrambled, as they must be.
[[nodiscard]] inline float owen_scrambled_radical_inverse(int base_index, uint64_t a, uint32_t hash) {
  const int ibase = kPrimes[base_index];
  const auto base = static_cast<uint32_t>(ibase);
  const float inv_base = 1.0f / static_cast<float>(ibase);
  float inv_base_m = 1.0f;
  uint64_t reversed = 0;
  while (1.0f - inv_base_m < 1.0f) {
    uint64_t next = 0;
    uint32_t digit = 0;
    if (a != 0) div_mod_digit(a, base, next, digit);
    const auto digit_hash = static_cast<uint32_t>(mix_bits(hash ^ reversed));
    digit = permutation_element(digit, base, digit_hash);
    reversed = reversed * base + digit;
    inv_base_m *= inv_base;
    a = next;
  }
  return std::min(inv_base_m * static_cast<float>(reversed), kOneMinusEpsilon);
}

// ---------------------------------------------------------------------------
// The sampler
// ---------------------------------------------------------------------------

/// Film-to-sequence mapping shared by all randomizations (pbrt-v4 HaltonSampler
/// constructor and StartPixelSample): dims 0/1 are scaled by 2^j x 3^k >=
/// min(resolution, 128), so the first 2^j*3^k Halton points put exactly one
/// point in each pixel of a 2^j x 3^k tile; pixel p's samples are then the
/// indices offset(p) + i * 2^j*3^k (offset found by the Chinese remainder
/// theorem). Beyond 128 pixels the tile repeats, exactly as in pbrt.
class HaltonPixelMapping {
 public:
  static constexpr int kMaxResolution = 128;

  HaltonPixelMapping(int width, int height);

  /// Index of the first sample of `pixel` in the global Halton sequence (< stride()).
  [[nodiscard]] uint64_t pixel_offset(glm::ivec2 pixel) const;
  [[nodiscard]] uint64_t stride() const { return stride_; }
  [[nodiscard]] glm::ivec2 base_scales() const { return base_scales_; }
  [[nodiscard]] glm::ivec2 base_exponents() const { return base_exponents_; }

 private:
  glm::ivec2 base_scales_{1, 1}, base_exponents_{0, 0};
  uint64_t mult_inverse_[2] = {0, 0};
  uint64_t stride_ = 1;
};

template <HaltonRandomization R>
class HaltonSampler {
 public:
  static constexpr HaltonRandomization kRandomization = R;

  explicit HaltonSampler(const SamplerSetup& setup)
      : mapping_(setup.width, setup.height), seed_(setup.seed), seed_mix_(mix_bits(setup.seed)) {
    if constexpr (R == HaltonRandomization::PermuteDigits)
      permutations_ = std::make_shared<const DigitPermutationTable>(setup.seed);
  }

  /// Halton index = offset(pixel) + sample_index * stride, in 64 bits: with
  /// stride up to 128*243 = 31104 it is exact for sample indices below ~5.9e14.
  void start_pixel_sample(glm::ivec2 pixel, uint64_t sample_index, int dimension = 0) {
    pixel_ = pixel;
    sample_index_ = sample_index;
    halton_index_ = mapping_.pixel_offset(pixel) + sample_index * mapping_.stride();
    dimension_ = std::max(2, dimension);  // dims 0/1 belong to get_pixel2d()
  }

  float get1d() { return sample_dimension(dimension_++); }

  glm::vec2 get2d() {
    const int d = dimension_;
    dimension_ += 2;
    return {sample_dimension(d), sample_dimension(d + 1)};
  }

  /// In-pixel film offset from Halton dims 0 and 1 with the pixel's tile
  /// digits stripped (pbrt-v4 GetPixel2D). As in pbrt it is never randomized:
  /// the pixel itself is encoded in these digits. Does not consume dimensions.
  [[nodiscard]] glm::vec2 get_pixel2d() const {
    return {radical_inverse_fixed<2>(halton_index_ >> mapping_.base_exponents().x),
            radical_inverse_fixed<3>(halton_index_ / static_cast<uint64_t>(mapping_.base_scales().y))};
  }

  [[nodiscard]] uint64_t halton_index() const { return halton_index_; }
  [[nodiscard]] const HaltonPixelMapping& mapping() const { return mapping_; }

  /// Value of dimension `dim` for the current pixel sample.
  [[nodiscard]] float sample_dimension(int dim) const {
    if (dim >= kPrimeTableSize) [[unlikely]] {
      // No prime base left. pbrt wraps back to dimension 2, which silently
      // repeats earlier dimensions (correlating them); instead return a
      // hashed uniform value, a pure function of (seed, pixel, sample index,
      // dim). These deep dimensions are then plain (unstratified) Monte Carlo.
      const uint64_t h = hash(seed_, pixel_.x, pixel_.y, sample_index_, dim);
      return std::min(static_cast<uint32_t>(h >> 32) * 0x1p-32f, kOneMinusEpsilon);
    }
    if constexpr (R == HaltonRandomization::None) {
      return radical_inverse(dim, halton_index_);
    } else if constexpr (R == HaltonRandomization::PermuteDigits) {
      return scrambled_radical_inverse(dim, halton_index_, *permutations_);
    } else {
      // pbrt-v4's per-dimension hash MixBits(1 + (dim << 4)), xor the mixed
      // seed; mix_bits(0) == 0, so seed 0 reproduces pbrt's scramble.
      const auto h = static_cast<uint32_t>(mix_bits(1 + (static_cast<uint64_t>(dim) << 4)) ^ seed_mix_);
      return owen_scrambled_radical_inverse(dim, halton_index_, h);
    }
  }

 private:
  HaltonPixelMapping mapping_;
  uint64_t seed_ = 0, seed_mix_ = 0;
  std::shared_ptr<const DigitPermutationTable> permutations_;  // PermuteDigits only
  glm::ivec2 pixel_{0, 0};
  uint64_t sample_index_ = 0;
  uint64_t halton_index_ = 0;
  int dimension_ = 2;
};

using HaltonNoneSampler = HaltonSampler<HaltonRandomization::None>;
using HaltonPermuteSampler = HaltonSampler<HaltonRandomization::PermuteDigits>;
using HaltonOwenSampler = HaltonSampler<HaltonRandomization::Owen>;

}  // namespace tessera
