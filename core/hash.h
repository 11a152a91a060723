#pragma once
/// Integer hashing for samplers (as in pbrt-v4 util/hash.h and util/math.h):
/// deterministic, seedable bit mixing so that every random decision can be a
/// pure function of its inputs (seed, pixel, sample index, dimension, ...)
/// instead of state that depends on evaluation order.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace tessera {

/// 64-bit finalizer (David Stafford's "Mix13" variant of MurmurHash3's fmix64,
/// pbrt-v4's MixBits): a bijection on uint64_t with good avalanche, cheap
/// enough to call per digit in the Owen scrambler.
[[nodiscard]] constexpr uint64_t mix_bits(uint64_t v) {
  v ^= (v >> 31);
  v *= 0x7fb5d329728ea185ULL;
  v ^= (v >> 27);
  v *= 0x81dadef4bc2dd44dULL;
  v ^= (v >> 33);
  return v;
}

/// MurmurHash64A (Austin Appleby) over a byte buffer; bytes are read with
/// memcpy, so the buffer needs no particular alignment.
[[nodiscard]] inline uint64_t murmur_hash64a(const void* key, size_t len, uint64_t seed = 0) {
  constexpr uint64_t m = 0xc6a4a7935bd1e995ULL;
  constexpr int r = 47;
  const auto* bytes = static_cast<const unsigned char*>(key);
  uint64_t h = seed ^ (static_cast<uint64_t>(len) * m);

  const size_t n_blocks = len / 8;
  for (size_t i = 0; i < n_blocks; ++i) {
    uint64_t k;
    std::memcpy(&k, bytes + 8 * i, 8);
    k *= m;
    k ^= k >> r;
    k *= m;
    h ^= k;
    h *= m;
  }

  const unsigned char* tail = bytes + 8 * n_blocks;
  switch (len & 7) {
    case 7: h ^= uint64_t(tail[6]) << 48; [[fallthrough]];
    case 6: h ^= uint64_t(tail[5]) << 40; [[fallthrough]];
    case 5: h ^= uint64_t(tail[4]) << 32; [[fallthrough]];
    case 4: h ^= uint64_t(tail[3]) << 24; [[fallthrough]];
    case 3: h ^= uint64_t(tail[2]) << 16; [[fallthrough]];
    case 2: h ^= uint64_t(tail[1]) << 8; [[fallthrough]];
    case 1:
      h ^= uint64_t(tail[0]);
      h *= m;
      break;
    default: break;
  }

  h ^= h >> r;
  h *= m;
  h ^= h >> r;
  return h;
}

/// Hash of a few values (integers, enums, glm::ivec2, ...), pbrt-v4's Hash():
/// their bytes are packed back to back and run through MurmurHash64A. Only
/// types whose bytes are their value (no padding, no ±0.0 floats) are
/// accepted, so equal arguments always give equal hashes.
template <typename... Args>
  requires(sizeof...(Args) > 0 && (std::has_unique_object_representations_v<Args> && ...))
[[nodiscard]] inline uint64_t hash(const Args&... args) {
  constexpr size_t size = (sizeof(Args) + ...);
  unsigned char buf[size];
  size_t offset = 0;
  ((std::memcpy(buf + offset, &args, sizeof(Args)), offset += sizeof(Args)), ...);
  return murmur_hash64a(buf, size, 0);
}

/// Element i of a pseudo-random permutation of {0, ..., n-1} selected by
/// `seed` (Kensler 2013, "Correlated Multi-Jittered Sampling"; pbrt-v4's
/// PermutationElement): a bijective hash on the next power of two, with
/// cycle walking until the result lands below n. O(1) memory, no tables.
/// `mod_n(x)` must return x % n; hot callers pass a division-free version.
template <typename ModN>
[[nodiscard]] constexpr uint32_t permutation_element_with(uint32_t i, uint32_t n, uint32_t seed, ModN mod_n) {
  uint32_t w = n - 1;
  w |= w >> 1;
  w |= w >> 2;
  w |= w >> 4;
  w |= w >> 8;
  w |= w >> 16;
  const uint32_t p = seed;
  do {
    i ^= p;
    i *= 0xe170893du;
    i ^= p >> 16;
    i ^= (i & w) >> 4;
    i ^= p >> 8;
    i *= 0x0929eb3fu;
    i ^= p >> 23;
    i ^= (i & w) >> 1;
    i *= 1u | p >> 27;
    i *= 0x6935fa69u;
    i ^= (i & w) >> 11;
    i *= 0x74dcb303u;
    i ^= (i & w) >> 2;
    i *= 0x9e501cc3u;
    i ^= (i & w) >> 2;
    i *= 0xc860a3dfu;
    i &= w;
    i ^= i >> 5;
  } while (i >= n);
  return mod_n(i + p);
}

[[nodiscard]] constexpr uint32_t permutation_element(uint32_t i, uint32_t n, uint32_t seed) {
  return permutation_element_with(i, n, seed, [n](uint32_t x) { return x % n; });
}

}  // namespace tessera
