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
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>

namespace tessera {

enum class HaltonRandomization { None, PermuteDigits, Owen };

// ---------------------------------------------------------------------------
// Digit extraction
// ---------------------------------------------------------------------------

__extension__ typedef unsigned __int128 Uint128;  // GCC/Clang builtin; __extension__ silences -Wpedantic

/// Division by a runtime-constant divisor d >= 2 without a divide instruction
/// for 32-bit dividends (Lemire, Kaser & Kurz 2019, "Faster remainder by
/// direct computation": q = (M * n) >> 64 with M = ceil(2^64 / d) is exact
/// for every 32-bit n). Digit loops are chains of such divisions, and a
/// hardware divide is 3-6x the latency of the multiply.
struct FastDivisor {
  uint32_t d = 2;
  uint64_t magic = 0;

  constexpr FastDivisor() = default;
  constexpr explicit FastDivisor(uint32_t divisor) : d(divisor), magic(~uint64_t{0} / divisor + 1) {}

  [[nodiscard]] uint32_t mod(uint32_t a) const {
    const auto q = static_cast<uint32_t>((static_cast<Uint128>(magic) * a) >> 64);
    return a - q * d;
  }

  /// q = a / d, r = a % d (64-bit dividends fall back to the hardware divide).
  void div_mod(uint64_t a, uint64_t& q, uint32_t& r) const {
    if (a <= 0xFFFFFFFFu) {
      const auto q32 = static_cast<uint32_t>((static_cast<Uint128>(magic) * a) >> 64);
      q = q32;
      r = static_cast<uint32_t>(a) - q32 * d;
    } else {
      q = a / d;
      r = static_cast<uint32_t>(a - q * d);
    }
  }
};

inline constexpr std::array<FastDivisor, kPrimeTableSize> kPrimeDivisors = [] {
  std::array<FastDivisor, kPrimeTableSize> divisors{};
  for (int i = 0; i < kPrimeTableSize; ++i) divisors[i] = FastDivisor(static_cast<uint32_t>(kPrimes[i]));
  return divisors;
}();

// ---------------------------------------------------------------------------
// Radical inverses
// ---------------------------------------------------------------------------

/// Base-2 radical inverse: mirroring the bits of a 64-bit index about the
/// radix point is a bit reversal (same value pbrt's digit loop computes).
[[nodiscard]] inline float radical_inverse_base2(uint64_t v) {
  v = ((v >> 1) & 0x5555555555555555ULL) | ((v & 0x5555555555555555ULL) << 1);
  v = ((v >> 2) & 0x3333333333333333ULL) | ((v & 0x3333333333333333ULL) << 2);
  v = ((v >> 4) & 0x0F0F0F0F0F0F0F0FULL) | ((v & 0x0F0F0F0F0F0F0F0FULL) << 4);
  v = ((v >> 8) & 0x00FF00FF00FF00FFULL) | ((v & 0x00FF00FF00FF00FFULL) << 8);
  v = ((v >> 16) & 0x0000FFFF0000FFFFULL) | ((v & 0x0000FFFF0000FFFFULL) << 16);
  v = (v >> 32) | (v << 32);
  return std::min(static_cast<float>(v) * 0x1p-64f, kOneMinusEpsilon);
}

/// Radical inverse of `a` in base kPrimes[base_index] (pbrt-v4 RadicalInverse):
/// the digits of `a`, mirrored about the radix point. Loops while a > 0, so
/// all 64 bits of the index count.
[[nodiscard]] inline float radical_inverse(int base_index, uint64_t a) {
  if (base_index == 0) return radical_inverse_base2(a);
  const FastDivisor& div = kPrimeDivisors[base_index];
  const float inv_base = 1.0f / static_cast<float>(div.d);
  // `reversed` < base^k after k digits: stop before it could overflow 64 bits.
  // Only indices above ~2^63 / base get there (1.2e15 for base 7919), and the
  // digits dropped then are worth less than base * 2^-63 <= 2^-50 in total.
  const float min_inv_base_n = static_cast<float>(div.d) * 0x1p-63f;
  float inv_base_n = 1.0f;
  uint64_t reversed = 0;
  while (a != 0 && inv_base_n >= min_inv_base_n) {
    uint64_t next;
    uint32_t digit;
    div.div_mod(a, next, digit);
    reversed = reversed * div.d + digit;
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
  const FastDivisor& div = kPrimeDivisors[base_index];
  const float inv_base = 1.0f / static_cast<float>(div.d);
  float inv_base_m = 1.0f;
  uint64_t reversed = 0;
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

/// Per-dimension hash of the Owen scramble: pbrt-v4's MixBits(1 + (dim << 4)),
/// xor the mixed seed. mix_bits(0) == 0, so seed 0 reproduces pbrt exactly.
[[nodiscard]] constexpr uint32_t owen_dimension_hash(int dim, uint64_t seed_mix) {
  return static_cast<uint32_t>(mix_bits(1 + (static_cast<uint64_t>(dim) << 4)) ^ seed_mix);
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
  const FastDivisor& div = kPrimeDivisors[base_index];
  uint64_t next;
  uint32_t low_digits;
  prefix.size.div_mod(a, next, low_digits);
  uint64_t reversed = prefix.reversed[low_digits];
  a = next;
  const float inv_base = 1.0f / static_cast<float>(div.d);
  float inv_base_m = prefix.inv_base_m;
  while (1.0f - inv_base_m < 1.0f) {
    uint64_t q = 0;
    uint32_t digit = 0;
    if (a != 0) div.div_mod(a, q, digit);
    const auto digit_hash = static_cast<uint32_t>(mix_bits(hash ^ reversed));
    digit = permutation_element_with(digit, div.d, digit_hash, [&div](uint32_t x) { return div.mod(x); });
    reversed = reversed * div.d + digit;
    inv_base_m *= inv_base;
    a = q;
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
    if constexpr (R == HaltonRandomization::PermuteDigits) permutations_ = DigitPermutationTable::shared(setup.seed);
    if constexpr (R == HaltonRandomization::Owen) owen_prefixes_ = OwenPrefixTable::shared(seed_mix_);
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
    return {radical_inverse_base2(halton_index_ >> mapping_.base_exponents().x),
            radical_inverse(1, halton_index_ / static_cast<uint64_t>(mapping_.base_scales().y))};
  }

  [[nodiscard]] uint64_t halton_index() const { return halton_index_; }
  [[nodiscard]] const HaltonPixelMapping& mapping() const { return mapping_; }

  /// Value of dimension `dim` (>= 2) for the current pixel sample.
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
      const uint32_t h = owen_dimension_hash(dim, seed_mix_);
      if (const OwenPrefixTable::Prefix* prefix = owen_prefixes_->prefix(dim))
        return owen_scrambled_radical_inverse(dim, halton_index_, h, *prefix);
      return owen_scrambled_radical_inverse(dim, halton_index_, h);
    }
  }

 private:
  HaltonPixelMapping mapping_;
  uint64_t seed_ = 0, seed_mix_ = 0;
  std::shared_ptr<const DigitPermutationTable> permutations_;  // PermuteDigits only
  std::shared_ptr<const OwenPrefixTable> owen_prefixes_;       // Owen only
  glm::ivec2 pixel_{0, 0};
  uint64_t sample_index_ = 0;
  uint64_t halton_index_ = 0;
  int dimension_ = 2;
};

using HaltonNoneSampler = HaltonSampler<HaltonRandomization::None>;
using HaltonPermuteSampler = HaltonSampler<HaltonRandomization::PermuteDigits>;
using HaltonOwenSampler = HaltonSampler<HaltonRandomization::Owen>;

}  // namespace tessera
