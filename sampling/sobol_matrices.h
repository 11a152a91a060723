#pragma once
/// Generator matrices of the first four Sobol dimensions (Joe & Kuo 2008,
/// new-joe-kuo-6.21201: dimension 1 is the van der Corput sequence; then
/// (s, a, m) = (1, 0, {1}), (2, 1, {1, 3}), (3, 1, {1, 3, 1})), 32 bits, and
/// byte tables that evaluate x = sum_k bit_k(index) * V[k] (over GF(2)) with
/// four lookups, in the bit-reversed domain where the Laine–Karras hash works.
#include "sampling/base2_scramble.h"

#include <array>
#include <cstdint>

namespace tessera {

inline constexpr int kSobolDims = 4;

/// V[c][k]: direction number of index bit k for component c (MSB = first binary digit).
inline constexpr std::array<std::array<uint32_t, 32>, kSobolDims> kSobolDirections = [] {
  struct Poly {
    int s;
    uint32_t a;
    uint32_t m[3];
  };
  constexpr Poly polys[kSobolDims - 1] = {{1, 0, {1, 0, 0}}, {2, 1, {1, 3, 0}}, {3, 1, {1, 3, 1}}};
  std::array<std::array<uint32_t, 32>, kSobolDims> v{};
  for (int k = 0; k < 32; ++k) v[0][k] = uint32_t{1} << (31 - k);
  for (int c = 1; c < kSobolDims; ++c) {
    const Poly& p = polys[c - 1];
    for (int i = 0; i < 32; ++i) {  // Bratley & Fox's recurrence, 0-based
      if (i < p.s) {
        v[c][i] = p.m[i] << (31 - i);
      } else {
        uint32_t x = v[c][i - p.s] ^ (v[c][i - p.s] >> p.s);
        for (int k = 1; k < p.s; ++k)
          if ((p.a >> (p.s - 1 - k)) & 1u) x ^= v[c][i - k];
        v[c][i] = x;
      }
    }
  }
  return v;
}();

/// kSobolReversedTables[c][p][byte]: bit-reversed Sobol value contributed by
/// byte p of the *bit-reversed* index r (bit j of r is bit 31 - j of the
/// index): reverse(sobol_c(index)) = T[c][0][r & 255] ^ ... ^ T[c][3][r >> 24].
inline constexpr std::array<std::array<std::array<uint32_t, 256>, 4>, kSobolDims> kSobolReversedTables = [] {
  std::array<std::array<std::array<uint32_t, 256>, 4>, kSobolDims> t{};
  for (int c = 0; c < kSobolDims; ++c)
    for (int p = 0; p < 4; ++p)
      for (uint32_t byte = 0; byte < 256; ++byte) {
        uint32_t x = 0;
        for (int b = 0; b < 8; ++b)
          if ((byte >> b) & 1u) x ^= reverse_bits32(kSobolDirections[c][31 - (8 * p + b)]);
        t[c][p][byte] = x;
      }
  return t;
}();

/// The same tables interleaved by component, [p][byte][c], so that one
/// 16-byte load yields a byte's contribution to all four components.
inline constexpr auto kSobolReversedTables4 = [] {
  std::array<std::array<std::array<uint32_t, kSobolDims>, 256>, 4> t{};
  for (int c = 0; c < kSobolDims; ++c)
    for (int p = 0; p < 4; ++p)
      for (int byte = 0; byte < 256; ++byte) t[p][byte][c] = kSobolReversedTables[c][p][byte];
  return t;
}();

/// reverse_bits32(sobol_c(index)) given r = reverse_bits32(index).
[[nodiscard]] inline uint32_t sobol_reversed(int c, uint32_t r) {
  const auto& t = kSobolReversedTables[c];
  return t[0][r & 0xFFu] ^ t[1][(r >> 8) & 0xFFu] ^ t[2][(r >> 16) & 0xFFu] ^ t[3][r >> 24];
}

/// Plain Sobol value (the matrix-vector product bit by bit): the reference.
[[nodiscard]] constexpr uint32_t sobol_reference(int c, uint32_t index) {
  uint32_t x = 0;
  for (int k = 0; index != 0; ++k, index >>= 1)
    if (index & 1u) x ^= kSobolDirections[c][k];
  return x;
}

}  // namespace tessera
