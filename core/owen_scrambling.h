#pragma once
/// Owen scrambling of radical inverses: the pbrt-v4-exact digit loop (the
/// reference), its table-accelerated equivalent, and the fast variant the
/// halton-owen sampler uses (owen_fast_radical_inverse below).
#include "hash.h"
#include "math.h"
#include "primes.h"
#include "radical_inverse.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>

namespace tessera {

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

}  // namespace tessera
