#pragma once
/// Owen scrambling of radical inverses, the fast variant the halton-owen
/// sampler uses (owen_fast_radical_inverse below). pbrt-v4's exact digit
/// loop, the reference it is checked and timed against, is in
/// lab/halton_owen_pbrt.h.
#include "core/hash.h"
#include "core/math.h"
#include "sampling/primes.h"
#include "sampling/radical_inverse.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace tessera {

// ---------------------------------------------------------------------------
// Fast Owen scrambling: Owen's mean, variance and stratification, not pbrt's bits
// ---------------------------------------------------------------------------
//
// pbrt's loop takes ~25 serial (hash -> cycle-walking permutation) steps per
// value in base 2 and ~11 in base 5, most of them for digits the index does
// not have. owen_fast_radical_inverse() replaces it by two independent table
// lookups and at most one hash:
//  - The first digits are cut into (at most) two groups of at most
//    2^kOwenGroupBits[g] values. Each group g of a dimension has one table: a
//    nested uniform scramble sigma_g of the group's digits (a tree of random
//    digit permutations, like pbrt's). Group 0 looks up its digits; group 1
//    looks up (its digits + r(cell)) mod base^digits, where the cell is
//    group 0's digits and r a pairwise-independent hash of it
//    (multiply-add-shift, Dietzfelbinger 1996). Adding r (carries run
//    towards deeper digits) and applying a nested scramble both map each
//    elementary interval onto one of the same size, so these digits are
//    stratified exactly as by Owen scrambling, for indices of any length.
//  - If a float resolves more digits than the groups hold (kOwenBaseInfo
//    says how many: float_digits), the rest is a uniform random fraction of
//    the smallest cell, hashed from the whole index. In a nested uniform
//    scramble that is what the digits below a cell are for a point alone in
//    its cell, and a pixel's samples only share such a cell beyond
//    base^exact_digits samples (>= 4489 for every base, >= 50653 for the
//    bases of dimensions 2..17; see OwenBaseInfo).
// The two-point law is then Owen's (up to that sample count): two points in
// different group-0 cells get independent uniform shifts, hence independent
// uniform deeper digits; two in the same cell share the shift and sigma_1
// splits them as a nested uniform scramble does; tails are independent.
// Mean and variance of a scrambled estimator depend on nothing else (they
// are sums over pairs of points; Owen 1997), so both are Owen's. What
// differs is the joint law of three or more points once cells hold several
// points (cells share sigma_1), and the bits: the values are not pbrt-v4's.
// lab/halton_owen_pbrt.h keeps pbrt's exact loop as the reference.

/// Largest group tables, in entries: group 0 may hold up to 2^12 (8 KB),
/// group 1 up to 2^10 (2 KB). The tables of the ~50 dimensions a path of
/// the profiling setup (cornell-bunny 500², 3×3 spp, depth 10) uses then
/// take ~80 KB, which keeps them in L1/L2 beside the BVH (2^13 for both
/// gave visibly slower renders here), while each base keeps at least 2
/// exact digits and base^exact_digits >= 4489.
inline constexpr int kOwenGroupBits[2] = {12, 10};

struct OwenBaseInfo {
  int float_digits = 0;          ///< pbrt's loop length: digits until base^-k underflows a float's precision
  float inv_base_digits = 1.0f;  ///< base^-float_digits, computed as pbrt's loop does
  int group_digits[2] = {0, 0};  ///< digits of the two groups (the second may be 0)
  int exact_digits = 0;          ///< group_digits[0] + group_digits[1] <= float_digits
  double inv_base_exact = 1.0;   ///< base^-exact_digits
};

inline constexpr std::array<OwenBaseInfo, kPrimeTableSize> kOwenBaseInfo = [] {
  std::array<OwenBaseInfo, kPrimeTableSize> info{};
  for (int i = 0; i < kPrimeTableSize; ++i) {
    const int base = kPrimes[i];
    OwenBaseInfo& b = info[i];
    const float inv_base = 1.0f / static_cast<float>(base);
    while (1.0f - b.inv_base_digits < 1.0f) {  // the loop condition of pbrt's OwenScrambledRadicalInverse
      ++b.float_digits;
      b.inv_base_digits *= inv_base;
    }
    int left = b.float_digits;
    for (int g = 0; g < 2 && left > 0; ++g) {
      int digits = 1;  // a group holds at least one digit, whatever the base
      for (uint64_t size = uint64_t(base) * uint64_t(base); size <= (uint64_t{1} << kOwenGroupBits[g]) && digits < left;
           size *= uint64_t(base))
        ++digits;
      b.group_digits[g] = digits;
      left -= digits;
    }
    b.exact_digits = b.group_digits[0] + b.group_digits[1];
    for (int d = 0; d < b.exact_digits; ++d) b.inv_base_exact /= base;
  }
  return info;
}();

/// Per-dimension tables of the fast scramble, built on first use of a
/// dimension (thread-safe; each is a pure function of (seed, dimension), so
/// who builds it never matters) and shared by every sampler of the seed.
class OwenFastTable {
 public:
  /// One cache line per dimension, stored contiguously.
  struct alignas(64) Dim {
    uint64_t magic[2] = {0, 0};                     ///< FastDivisor magics of size[0], size[1]
    const uint16_t* sigma[2] = {nullptr, nullptr};  ///< base^group_digits entries, output digits most significant first;
                                                    ///< sigma[1] is null without a second group
    uint64_t alpha = 0, beta = 0;                   ///< the shift hash of group 1 (beta also seeds the tail hash)
    double scale = 1.0;                             ///< base^-exact_digits
    uint16_t size[2] = {1, 1};                      ///< base^group_digits (<= 7919)
    uint8_t tail = 0;                               ///< 1 when exact_digits < float_digits

    [[nodiscard]] FastDivisor divisor(int g) const {
      FastDivisor d;
      d.d = size[g];
      d.magic = magic[g];
      return d;
    }
  };
  static_assert(sizeof(Dim) == 64);

  explicit OwenFastTable(uint64_t seed_mix);
  /// Cached per seed like DigitPermutationTable::shared().
  [[nodiscard]] static std::shared_ptr<const OwenFastTable> shared(uint64_t seed_mix);
  OwenFastTable(const OwenFastTable&) = delete;
  OwenFastTable& operator=(const OwenFastTable&) = delete;

  /// Tables of dimension `dim` in [2, kPrimeTableSize).
  [[nodiscard]] const Dim& dim(int dim) const {
    if (!ready_[dim].load(std::memory_order_acquire)) [[unlikely]] build(dim);
    return dims_[dim];
  }

 private:
  void build(int dim) const;

  uint64_t seed_mix_;
  mutable std::array<std::atomic<bool>, kPrimeTableSize> ready_{};
  mutable std::array<Dim, kPrimeTableSize> dims_{};                  // dims_[d] written once, before ready_[d]
  mutable std::vector<std::unique_ptr<uint16_t[]>> table_storage_;  // guarded by mutex_
  mutable std::mutex mutex_;
};

/// The first kOwenBaseInfo[base].exact_digits output digits of the fast
/// scramble of index `a`, as an integer (most significant digit first);
/// `t` = OwenFastTable::dim(base_index). These digits are exact, so tests
/// check stratification on them, free of float rounding.
[[nodiscard, gnu::always_inline]] inline uint64_t owen_fast_exact_digits(uint64_t a, const OwenFastTable::Dim& t) {
  uint64_t rest;
  uint32_t cell;
  t.divisor(0).div_mod(a, rest, cell);
  uint64_t reversed = t.sigma[0][cell];
  if (t.sigma[1] != nullptr) {
    uint64_t unused;
    uint32_t digits;
    t.divisor(1).div_mod(rest, unused, digits);
    const uint32_t size = t.size[1];
    // r: the top 32 bits of the 2-independent hash, range-reduced (bias < size / 2^32).
    const auto shift = static_cast<uint32_t>((((t.alpha * cell + t.beta) >> 32) * size) >> 32);
    uint32_t w = digits + shift;
    if (w >= size) w -= size;
    reversed = reversed * size + t.sigma[1][w];
  }
  return reversed;
}

/// Owen-scrambled radical inverse of `a` in base kPrimes[dim], fast variant
/// (see above); `t` = OwenFastTable::dim(dim).
[[nodiscard, gnu::always_inline]] inline float owen_fast_radical_inverse(const OwenFastTable::Dim& t, uint64_t a) {
  double v = static_cast<double>(owen_fast_exact_digits(a, t));
  if (t.tail) v += static_cast<double>(mix_bits(a ^ t.beta) >> 11) * 0x1p-53;
  return std::min(static_cast<float>(v * t.scale), kOneMinusEpsilon);
}

}  // namespace tessera
