#pragma once
/// Base-2 Owen scrambling by hashing (Laine & Karras 2011, "Stratified
/// sampling for stochastic transparency"; Burley 2020, "Practical Hash-based
/// Owen Scrambling", JCGT 9(4)): in bit-reversed order, a nested uniform
/// scramble flips each bit as a function of the bits *below* it, which is
/// exactly what adding a seed and xor-ing in even multiples does (carries and
/// products only move information upwards). One reversal in, a few
/// multiplies, one reversal out: no per-digit loop.
#include "core/math.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace tessera {

// The functions below are templates over U = uint32_t or a GCC/Clang vector
// of uint32_t (lane-wise: the Sobol sampler scrambles four values at once).

template <typename U>
[[nodiscard]] constexpr U reverse_bits32(U v) {
  v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
  v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
  v = ((v >> 4) & 0x0F0F0F0Fu) | ((v & 0x0F0F0F0Fu) << 4);
  v = ((v >> 8) & 0x00FF00FFu) | ((v & 0x00FF00FFu) << 8);
  return (v >> 16) | (v << 16);
}

/// Burley's improved Laine–Karras hash (JCGT 2020, listing 3). Operates on a
/// bit-reversed value: output bit k depends only on input bits 0..k and the seed.
template <typename U>
[[nodiscard]] constexpr U laine_karras_permutation(U x, U seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}

/// Owen scrambling of a 32-bit binary fraction (or of an index read as one):
/// a bijection that maps every elementary dyadic interval onto one of the
/// same size, so nets stay nets.
[[nodiscard]] constexpr uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed) {
  return reverse_bits32(laine_karras_permutation(reverse_bits32(x), seed));
}

/// Four uint32_t / int32_t / float lanes (GCC/Clang vector extension: the
/// compiler emits SSE/AVX code for whatever the target has).
typedef uint32_t U32x4 __attribute__((vector_size(16)));
typedef int32_t I32x4 __attribute__((vector_size(16)));
typedef float F32x4 __attribute__((vector_size(16)));

/// The leading 24 significant bits of x (the rest cleared): converting the
/// result to float is exact.
[[nodiscard]] inline uint32_t keep_24_significant_bits(uint32_t x) {
  const int shift = std::max(0, 8 - std::countl_zero(x));
  return (x >> shift) << shift;
}

/// Lane-wise; the bit length comes from the exponent of (float)(x / 2),
/// which can round up to the next power of two and then keeps one bit
/// fewer: still exact, still <= x.
[[nodiscard]] inline U32x4 keep_24_significant_bits(U32x4 x) {
  const F32x4 approx = __builtin_convertvector((I32x4)(x >> 1), F32x4);
  I32x4 bits;
  std::memcpy(&bits, &approx, sizeof(bits));
  I32x4 shift = (bits >> 23) - 127 + 2 - 24;  // bit length of x (or one more), minus 24
  shift = shift < 0 ? 0 : shift;
  const U32x4 s = (U32x4)shift;
  return (x >> s) << s;
}

/// x * 2^-32 as a float in [0, 1), rounded toward zero: only x's 24 leading
/// significant bits are kept, so the conversion is exact and never rounds up
/// across a dyadic cell edge (nor to 1.0). Elementary intervals of the 32-bit
/// value are therefore exactly those of the float.
[[nodiscard]] inline float fraction_to_float(uint32_t x) {
  return static_cast<float>(keep_24_significant_bits(x)) * 0x1p-32f;
}

/// fraction_to_float lane-wise.
[[nodiscard]] inline F32x4 fraction_to_float(U32x4 x) {
  x = keep_24_significant_bits(x);
  // Unsigned to float without rounding: the low 31 bits convert exactly (<= 24
  // significant bits), and the top bit adds 2^31 exactly.
  const F32x4 low = __builtin_convertvector((I32x4)(x & 0x7FFFFFFFu), F32x4);
  const F32x4 high = __builtin_convertvector((I32x4)(x >> 31), F32x4) * 0x1p31f;
  return (low + high) * 0x1p-32f;
}

}  // namespace tessera
