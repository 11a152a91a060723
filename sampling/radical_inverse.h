#pragma once
/// Radical inverses (pbrt-v4 util/lowdiscrepancy.h) and the division-free
/// digit extraction their loops run on.
#include "core/math.h"
#include "sampling/primes.h"

#include <algorithm>
#include <array>
#include <cstdint>

namespace tessera {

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

namespace detail {

/// Base-3 radical inverse tables: digits are taken five at a time (3^5 = 243).
struct Base3Tables {
  std::array<uint8_t, 243> reversed5{};  ///< the 5-digit reversal of c
  std::array<uint8_t, 243> reversed{};   ///< the reversal of c's own digits
  std::array<uint8_t, 243> n_digits{};   ///< digits of c (0 for c = 0)
  std::array<float, 48> inv_pow{};       ///< 3^-n, multiplied out in float as pbrt's loop does
};

inline constexpr Base3Tables kBase3 = [] {
  Base3Tables t{};
  for (int c = 0; c < 243; ++c) {
    int rev5 = 0, rev = 0, n = 0;
    for (int i = 0, a = c; i < 5; ++i, a /= 3) rev5 = rev5 * 3 + a % 3;
    for (int a = c; a != 0; a /= 3, ++n) rev = rev * 3 + a % 3;
    t.reversed5[c] = static_cast<uint8_t>(rev5);
    t.reversed[c] = static_cast<uint8_t>(rev);
    t.n_digits[c] = static_cast<uint8_t>(n);
  }
  float inv = 1.0f;
  for (float& p : t.inv_pow) {
    p = inv;
    inv *= 1.0f / 3.0f;
  }
  return t;
}();

}  // namespace detail

/// radical_inverse(1, a), bit for bit, five digits per step: the film offset
/// of every Halton pixel sample needs one.
[[nodiscard]] inline float radical_inverse_base3(uint64_t a) {
  if (a >= (uint64_t{1} << 40)) [[unlikely]] return radical_inverse(1, a);  // keeps n within the table
  static constexpr FastDivisor k243(243);
  uint64_t reversed = 0;
  int n = 0;
  while (a >= 243) {
    uint64_t q;
    uint32_t c;
    k243.div_mod(a, q, c);
    reversed = reversed * 243 + detail::kBase3.reversed5[c];
    n += 5;
    a = q;
  }
  const int m = detail::kBase3.n_digits[a];
  static constexpr uint32_t kPow3[6] = {1, 3, 9, 27, 81, 243};
  reversed = reversed * kPow3[m] + detail::kBase3.reversed[a];
  n += m;
  return std::min(static_cast<float>(reversed) * detail::kBase3.inv_pow[n], kOneMinusEpsilon);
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

}  // namespace tessera
