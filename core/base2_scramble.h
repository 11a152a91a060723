#pragma once
/// Base-2 Owen scrambling by hashing (Laine & Karras 2011, "Stratified
/// sampling for stochastic transparency"; Burley 2020, "Practical Hash-based
/// Owen Scrambling", JCGT 9(4)): in bit-reversed order, a nested uniform
/// scramble flips each bit as a function of the bits *below* it, which is
/// exactly what adding a seed and xor-ing in even multiples does (carries and
/// products only move information upwards). One reversal in, a few
/// multiplies, one reversal out: no per-digit loop.
#include "math.h"

#include <algorithm>
#include <bit>
#include <cstdint>

namespace tessera {

[[nodiscard]] constexpr uint32_t reverse_bits32(uint32_t v) {
  v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
  v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
  v = ((v >> 4) & 0x0F0F0F0Fu) | ((v & 0x0F0F0F0Fu) << 4);
  return __builtin_bswap32(v);
}

/// Burley's improved Laine–Karras hash (JCGT 2020, listing 3). Operates on a
/// bit-reversed value: output bit k depends only on input bits 0..k and the seed.
[[nodiscard]] constexpr uint32_t laine_karras_permutation(uint32_t x, uint32_t seed) {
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

/// x * 2^-32 as a float in [0, 1), rounded toward zero: only x's 24 leading
/// significant bits are kept, so the conversion is exact and never rounds up
/// across a dyadic cell edge (nor to 1.0). Elementary intervals of the 32-bit
/// value are therefore exactly those of the float.
[[nodiscard]] constexpr float fraction_to_float(uint32_t x) {
  const int shift = std::max(0, 8 - std::countl_zero(x));
  return static_cast<float>((x >> shift) << shift) * 0x1p-32f;
}

}  // namespace tessera
