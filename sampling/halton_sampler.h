#pragma once
/// Halton sampler with pbrt-v4's semantics (pbrt-v4 src/pbrt/samplers.h/.cpp,
/// util/lowdiscrepancy.h): one global Halton sequence is spread over the film
/// so that each pixel gets its own well-stratified subsequence, and dimensions
/// d >= 2 use prime base kPrimes[d] with an optional randomization.
#include "core/hash.h"
#include "sampling/owen_scrambling.h"
#include "sampling/radical_inverse.h"
#include "core/math.h"
#include "sampling/primes.h"
#include "sampling/sampler_type.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>

namespace tessera {

/// Owen is the fast nested scramble (owen_fast_radical_inverse: same
/// distribution, not bit-identical to pbrt; pbrt-v4's exact loop, the
/// reference, is lab/halton_owen_pbrt.h's HaltonOwenPbrtSampler).
enum class HaltonRandomization { None, PermuteDigits, Owen };

/// Number of base-`base` digits a float resolves, pbrt's DigitPermutation
/// loop condition `1 - (base - 1) * invBaseM < 1`.
[[nodiscard]] int scrambled_digit_count(int base);

/// Random digit permutations for every prime base (pbrt-v4 DigitPermutation /
/// ComputeRadicalInversePermutations): for base b, one permutation of
/// {0..b-1} per digit position, for as many digits as a float resolves.
/// All 1000 bases take 26 MB and ~150 ms to build, while a render touches a
/// few dozen, so each base's slice is built on first use (thread-safe, and a
/// pure function of (seed, base): results never depend on who built it).
class DigitPermutationTable {
 public:
  explicit DigitPermutationTable(uint64_t seed);
  /// The table for `seed` from a small process-wide cache of recently used
  /// seeds, so building a sampler per tile does not rebuild it (it is
  /// immutable in effect, so sharing cannot change any value).
  [[nodiscard]] static std::shared_ptr<const DigitPermutationTable> shared(uint64_t seed);
  DigitPermutationTable(const DigitPermutationTable&) = delete;
  DigitPermutationTable& operator=(const DigitPermutationTable&) = delete;

  /// Permutations of base kPrimes[base_index], digit-major:
  /// element [digit_index * base + digit_value].
  [[nodiscard]] const uint16_t* permutations(int base_index) const {
    const uint16_t* p = slices_[base_index].load(std::memory_order_acquire);
    if (p == nullptr) [[unlikely]] p = build(base_index);
    return p;
  }
  [[nodiscard]] int n_digits(int base_index) const { return n_digits_[base_index]; }
  [[nodiscard]] uint64_t seed() const { return seed_; }

 private:
  const uint16_t* build(int base_index) const;

  uint64_t seed_;
  std::array<uint8_t, kPrimeTableSize> n_digits_{};
  mutable std::array<std::atomic<const uint16_t*>, kPrimeTableSize> slices_{};
  mutable std::array<std::unique_ptr<uint16_t[]>, kPrimeTableSize> storage_{};  // guarded by mutex_
  mutable std::mutex mutex_;
};

/// Radical inverse with every digit position (including the zeros above the
/// index's top digit) sent through its own permutation (pbrt-v4
/// ScrambledRadicalInverse). A bijection per digit keeps all elementary
/// intervals intact, so stratification survives.
[[nodiscard]] inline float scrambled_radical_inverse(int base_index, uint64_t a,
                                                     const DigitPermutationTable& table) {
  const FastDivisor& div = kPrimeDivisors[base_index];
  const auto base = static_cast<int>(div.d);
  const uint16_t* perm = table.permutations(base_index);
  const int n_digits = table.n_digits(base_index);
  const float inv_base = 1.0f / static_cast<float>(base);
  float inv_base_m = 1.0f;
  uint64_t reversed = 0;
  for (int digit_index = 0; digit_index < n_digits; ++digit_index) {
    uint64_t next = 0;
    uint32_t digit = 0;
    if (a != 0) div.div_mod(a, next, digit);  // above the top digit every digit is 0
    reversed = reversed * div.d + perm[digit_index * base + static_cast<int>(digit)];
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

  /// Index of the first sample of `pixel` in the global Halton sequence (<
  /// stride()): two table lookups (x_terms_, y_terms_ hold each coordinate's
  /// CRT term mod stride, for the tile's 128 coordinates; & 127 is the
  /// tile's wrap-around, also for negative coordinates).
  [[nodiscard]] uint64_t pixel_offset(glm::ivec2 pixel) const {
    uint32_t sum = x_terms_[static_cast<uint32_t>(pixel.x) & (kMaxResolution - 1)] +
                   y_terms_[static_cast<uint32_t>(pixel.y) & (kMaxResolution - 1)];
    if (sum >= stride_) sum -= static_cast<uint32_t>(stride_);
    return sum;
  }
  [[nodiscard]] uint64_t stride() const { return stride_; }
  [[nodiscard]] glm::ivec2 base_scales() const { return base_scales_; }
  [[nodiscard]] glm::ivec2 base_exponents() const { return base_exponents_; }
  /// Divides by base_scales().y (3^k) without a divide instruction (when > 1).
  [[nodiscard]] const FastDivisor& y_scale_divisor() const { return y_scale_divisor_; }

 private:
  static_assert((kMaxResolution & (kMaxResolution - 1)) == 0, "pixel_offset wraps with a mask");
  glm::ivec2 base_scales_{1, 1}, base_exponents_{0, 0};
  uint64_t stride_ = 1;  // <= 128 * 243
  FastDivisor y_scale_divisor_;
  std::array<uint32_t, kMaxResolution> x_terms_{}, y_terms_{};
};

template <HaltonRandomization R>
class HaltonSampler {
 public:
  static constexpr HaltonRandomization kRandomization = R;

  explicit HaltonSampler(const SamplerSetup& setup)
      : mapping_(setup.width, setup.height), seed_(setup.seed), seed_mix_(mix_bits(setup.seed)) {
    if constexpr (R == HaltonRandomization::PermuteDigits) permutations_ = DigitPermutationTable::shared(setup.seed);
    if constexpr (R == HaltonRandomization::Owen) owen_fast_ = OwenFastTable::shared(seed_mix_);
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
    uint64_t y_digits = halton_index_;  // a 1-pixel-high film has no tile digits (and FastDivisor needs d >= 2)
    uint32_t unused;
    if (mapping_.base_scales().y > 1) mapping_.y_scale_divisor().div_mod(halton_index_, y_digits, unused);
    return {radical_inverse_base2(halton_index_ >> mapping_.base_exponents().x), radical_inverse_base3(y_digits)};
  }

  [[nodiscard]] uint64_t halton_index() const { return halton_index_; }
  [[nodiscard]] const HaltonPixelMapping& mapping() const { return mapping_; }

  /// Value of dimension `dim` (>= 2) for the current pixel sample.
  [[nodiscard, gnu::always_inline]] float sample_dimension(int dim) const {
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
      static_assert(R == HaltonRandomization::Owen);
      return owen_fast_radical_inverse(owen_fast_->dim(dim), halton_index_);
    }
  }

 private:
  HaltonPixelMapping mapping_;
  uint64_t seed_ = 0, seed_mix_ = 0;
  std::shared_ptr<const DigitPermutationTable> permutations_;  // PermuteDigits only
  std::shared_ptr<const OwenFastTable> owen_fast_;            // Owen only
  glm::ivec2 pixel_{0, 0};
  uint64_t sample_index_ = 0;
  uint64_t halton_index_ = 0;
  int dimension_ = 2;
};

using HaltonNoneSampler = HaltonSampler<HaltonRandomization::None>;
using HaltonPermuteSampler = HaltonSampler<HaltonRandomization::PermuteDigits>;
using HaltonOwenSampler = HaltonSampler<HaltonRandomization::Owen>;

}  // namespace tessera
