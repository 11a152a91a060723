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
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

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

// ---------------------------------------------------------------------------
// Fast Owen scrambling: Owen's mean, variance and stratification, not pbrt's bits
// ---------------------------------------------------------------------------
//
// pbrt's loop takes ~25 serial (hash -> cycle-walking permutation) steps per
// value in base 2 and ~11 in base 5. A float resolves only the first
// kOwenBaseInfo[b].float_digits digits of the radical inverse, so the value
// depends only on those digits of the index (pbrt's loop ignores the rest
// too). owen_fast_radical_inverse() gets all of them from 2 to 4
// independent table lookups, by cutting the digits into groups of at most
// 2^kOwenGroupBits values. Each group g of a dimension has one table: a
// nested uniform scramble sigma_g of the group's digits (a tree of random
// digit permutations, like pbrt's), shared by all cells. Group g looks up
// w_g = (its digits + r_g(cell)) mod base^digits, where the cell is the
// index's digits before the group (none for group 0) and r_g a
// pairwise-independent hash of it (multiply-add-shift, Dietzfelbinger
// 1996): two different cells get independent uniform shifts.
// Adding r (carries run towards deeper digits) and applying a nested
// scramble both map each elementary interval onto one of the same size, so
// every digit a float resolves is stratified exactly as by Owen scrambling,
// for indices of any length. And the two-point law is Owen's: two points in
// different cells get independent uniform shifts, hence independent uniform
// deeper digits; two points in the same cell share the shift and sigma_g
// splits them as a nested uniform scramble does. Mean and variance of a
// scrambled estimator depend on nothing else (they are sums over pairs of
// points; Owen 1997), so both are Owen's. What differs is the joint law of
// three or more points once cells hold several points (cells share
// sigma_g), and the bits: the values are not pbrt-v4's. The `OwenPbrt`
// randomization keeps pbrt's exact loop as the reference.

/// Largest group table (entries). The shifts are computed, not loaded, so a
/// value's lookups do not wait on each other; larger groups mean fewer of
/// them, smaller ones less cache.
inline constexpr int kOwenGroupBits = 13;

struct OwenBaseInfo {
  int float_digits = 0;          ///< pbrt's loop length: digits until base^-k underflows a float's precision
  float inv_base_digits = 1.0f;  ///< base^-float_digits, computed as pbrt's loop does
  int n_groups = 0;              ///< digit groups of at most 2^kOwenGroupBits values, as few as possible
};

inline constexpr std::array<OwenBaseInfo, kPrimeTableSize> kOwenBaseInfo = [] {
  std::array<OwenBaseInfo, kPrimeTableSize> info{};
  for (int i = 0; i < kPrimeTableSize; ++i) {
    const int base = kPrimes[i];
    OwenBaseInfo& b = info[i];
    const float inv_base = 1.0f / static_cast<float>(base);
    while (1.0f - b.inv_base_digits < 1.0f) {  // owen_scrambled_radical_inverse's loop condition
      ++b.float_digits;
      b.inv_base_digits *= inv_base;
    }
    int group_digits = 1;
    for (uint64_t size = uint64_t(base) * uint64_t(base); size <= (uint64_t{1} << kOwenGroupBits); size *= uint64_t(base))
      ++group_digits;
    b.n_groups = (b.float_digits + group_digits - 1) / group_digits;
  }
  return info;
}();

/// Per-dimension tables of the fast scramble, built on first use of a
/// dimension (thread-safe; each is a pure function of (seed, dimension), so
/// who builds it never matters) and shared by every sampler of the seed.
class OwenFastTable {
 public:
  static constexpr int kMaxGroups = 4;

  struct Group {
    const uint16_t* table = nullptr;  ///< sigma_g: size.d entries, output digits most significant first
    FastDivisor size;                 ///< base^digits
    uint64_t alpha = 0, beta = 0;     ///< the shift hash r_g (unused in group 0)
    uint32_t cell_place = 1;          ///< base^(digits of the groups before)
  };
  struct Dim {
    std::array<Group, kMaxGroups> groups{};
    int n_groups = 0;
  };

  explicit OwenFastTable(uint64_t seed_mix);
  /// Cached per seed like OwenPrefixTable::shared().
  [[nodiscard]] static std::shared_ptr<const OwenFastTable> shared(uint64_t seed_mix);
  OwenFastTable(const OwenFastTable&) = delete;
  OwenFastTable& operator=(const OwenFastTable&) = delete;

  /// Tables of dimension `dim` in [2, kPrimeTableSize).
  [[nodiscard]] const Dim& dim(int dim) const {
    const Dim* d = dims_[dim].load(std::memory_order_acquire);
    if (d == nullptr) [[unlikely]] d = build(dim);
    return *d;
  }

 private:
  const Dim* build(int dim) const;

  uint64_t seed_mix_;
  mutable std::array<std::atomic<const Dim*>, kPrimeTableSize> dims_{};
  mutable std::vector<std::unique_ptr<Dim>> dim_storage_;          // guarded by mutex_
  mutable std::vector<std::unique_ptr<uint16_t[]>> table_storage_;  // guarded by mutex_
  mutable std::mutex mutex_;
};

namespace detail {

/// owen_fast_radical_inverse for a dimension with G groups (unrolled).
template <int G>
[[nodiscard]] inline uint64_t owen_fast_digits(uint64_t a, const OwenFastTable::Dim& tables) {
  const OwenFastTable::Group& g0 = tables.groups[0];
  uint32_t cell;  // the index's digits consumed so far: < base^(float_digits - 1) < 2^25
  g0.size.div_mod(a, a, cell);
  uint64_t reversed = g0.table[cell];
  for (int g = 1; g < G; ++g) {
    const OwenFastTable::Group& grp = tables.groups[g];
    const uint32_t size = grp.size.d;
    uint32_t digits;
    grp.size.div_mod(a, a, digits);  // the last group drops digits a float cannot resolve
    // r_g: the top 32 bits of the 2-independent hash, range-reduced (bias < size / 2^32).
    const auto shift = static_cast<uint32_t>((((grp.alpha * cell + grp.beta) >> 32) * size) >> 32);
    uint32_t w = digits + shift;
    if (w >= size) w -= size;
    reversed = reversed * size + grp.table[w];
    cell += digits * grp.cell_place;
  }
  return reversed;
}

}  // namespace detail

/// Owen-scrambled radical inverse of `a` in base kPrimes[base_index], fast
/// variant (see above); `tables` = OwenFastTable::dim(base_index).
[[nodiscard]] inline float owen_fast_radical_inverse(int base_index, uint64_t a, const OwenFastTable::Dim& tables) {
  uint64_t reversed;
  switch (tables.n_groups) {
    case 1: reversed = detail::owen_fast_digits<1>(a, tables); break;
    case 2: reversed = detail::owen_fast_digits<2>(a, tables); break;
    case 3: reversed = detail::owen_fast_digits<3>(a, tables); break;
    default: reversed = detail::owen_fast_digits<4>(a, tables); break;
  }
  return std::min(static_cast<float>(reversed) * kOwenBaseInfo[base_index].inv_base_digits, kOneMinusEpsilon);
}

}  // namespace tessera
