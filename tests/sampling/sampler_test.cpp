// Tests for the sampler module: PCG32, hashing, primes, radical inverses,
// the Halton sampler (three randomizations), the independent sampler and the
// with_sampler() dispatcher.
#include "sampling/sampler.h"

#include "sampling/halton_sampler.h"
#include "core/hash.h"
#include "lab/halton_owen_pbrt.h"
#include "sampling/independent_sampler.h"
#include "core/pcg32.h"
#include "sampling/primes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <numeric>
#include <set>
#include <string>
#include <string_view>
#include <thread>
#include <type_traits>
#include <vector>

namespace tessera {
namespace {

constexpr uint64_t k2p32 = uint64_t{1} << 32;

constexpr SamplerType kAllTypes[] = {SamplerType::HaltonNone, SamplerType::HaltonPermute, SamplerType::HaltonOwen,
                                     SamplerType::Independent, SamplerType::SobolOwen};
constexpr SamplerType kHaltonTypes[] = {SamplerType::HaltonNone, SamplerType::HaltonPermute,
                                        SamplerType::HaltonOwen};

bool in_unit_interval(float v) { return v >= 0.0f && v < 1.0f; }

// ---------------------------------------------------------------------------
// PCG32
// ---------------------------------------------------------------------------

TEST(Pcg32, MatchesReferenceOutput) {
  // pcg32-global-demo / pcg32_srandom_r(&rng, 42u, 54u), first six outputs.
  Pcg32 rng(42u, 54u);
  const uint32_t expected[] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u, 0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
  for (uint32_t e : expected) EXPECT_EQ(rng.next_u32(), e);
}

TEST(Pcg32, AdvanceMatchesStepping) {
  for (uint64_t delta : {0ull, 1ull, 2ull, 7ull, 1000ull, 65537ull}) {
    Pcg32 stepped(123, 456), jumped(123, 456);
    for (uint64_t i = 0; i < delta; ++i) stepped.next_u32();
    jumped.advance(delta);
    EXPECT_EQ(stepped, jumped) << delta;
    EXPECT_EQ(stepped.next_u32(), jumped.next_u32());
  }
  Pcg32 a(9, 10), b(9, 10);
  for (int i = 0; i < 37; ++i) a.next_u32();
  a.advance(uint64_t(-37));  // wraps: steps backwards
  EXPECT_EQ(a, b);
}

TEST(Pcg32, FloatsInUnitIntervalWithMeanHalf) {
  Pcg32 rng(1, 2);
  double sum = 0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const float v = rng.next_float();
    ASSERT_TRUE(in_unit_interval(v));
    sum += v;
  }
  EXPECT_NEAR(sum / kN, 0.5, 5 * 0.2887 / std::sqrt(double(kN)));
}

TEST(Pcg32, StreamsDiffer) {
  Pcg32 a(1, 1), b(1, 2);
  int equal = 0;
  for (int i = 0; i < 64; ++i) equal += a.next_u32() == b.next_u32();
  EXPECT_LT(equal, 2);
}

// ---------------------------------------------------------------------------
// Hashing
// ---------------------------------------------------------------------------

TEST(Hash, MixBitsIsInjectiveOnSampleAndFixesZero) {
  EXPECT_EQ(mix_bits(0), 0u);
  std::set<uint64_t> seen;
  for (uint64_t i = 1; i <= 100000; ++i) seen.insert(mix_bits(i));
  EXPECT_EQ(seen.size(), 100000u);
}

TEST(Hash, DeterministicAndArgumentSensitive) {
  EXPECT_EQ(hash(1, 2, uint64_t{3}), hash(1, 2, uint64_t{3}));
  EXPECT_NE(hash(1, 2), hash(2, 1));
  EXPECT_NE(hash(1, 2), hash(1, 3));
  EXPECT_NE(hash(int32_t{1}), hash(int64_t{1}));  // different byte strings
  EXPECT_EQ(hash(glm::ivec2(4, 5), 6), hash(4, 5, 6));
  // Same bytes, same hash: hash() is MurmurHash64A over the packed arguments.
  const uint32_t words[3] = {7, 8, 9};
  EXPECT_EQ(hash(7u, 8u, 9u), murmur_hash64a(words, sizeof(words), 0));
  std::set<uint64_t> seen;
  for (int x = 0; x < 100; ++x)
    for (int y = 0; y < 100; ++y) seen.insert(hash(x, y, uint64_t{42}));
  EXPECT_EQ(seen.size(), 10000u);
}

TEST(Hash, MurmurTailLengths) {
  // Every tail length hashes, and changing the last byte changes the hash.
  unsigned char buf[24] = {};
  for (size_t len = 1; len <= sizeof(buf); ++len) {
    const uint64_t h0 = murmur_hash64a(buf, len);
    buf[len - 1] ^= 1;
    EXPECT_NE(h0, murmur_hash64a(buf, len)) << len;
    buf[len - 1] ^= 1;
  }
}

TEST(Hash, PermutationElementIsAPermutation) {
  for (uint32_t n : {1u, 2u, 3u, 5u, 7u, 16u, 17u, 100u, 547u, 1024u, 7919u}) {
    for (uint32_t seed : {0u, 1u, 0xdeadbeefu}) {
      std::vector<bool> hit(n, false);
      for (uint32_t i = 0; i < n; ++i) {
        const uint32_t p = permutation_element(i, n, seed);
        ASSERT_LT(p, n);
        ASSERT_FALSE(hit[p]) << "n=" << n << " seed=" << seed;
        hit[p] = true;
      }
    }
  }
}

// ---------------------------------------------------------------------------
// Primes and digit arithmetic
// ---------------------------------------------------------------------------

TEST(Primes, FirstThousand) {
  EXPECT_EQ(kPrimeTableSize, 1000);
  const int first[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29};
  for (int i = 0; i < 10; ++i) EXPECT_EQ(kPrimes[i], first[i]);
  EXPECT_EQ(kPrimes[999], 7919);
  for (int i = 0; i < kPrimeTableSize; ++i) {
    if (i > 0) {
      EXPECT_LT(kPrimes[i - 1], kPrimes[i]);
    }
    for (int d = 2; d * d <= kPrimes[i]; ++d) ASSERT_NE(kPrimes[i] % d, 0) << kPrimes[i];
  }
  // No prime skipped: there are exactly 1000 primes below 7920.
  int count = 0;
  for (int n = 2; n <= 7919; ++n) {
    bool prime = true;
    for (int d = 2; d * d <= n && prime; ++d) prime = n % d != 0;
    count += prime;
  }
  EXPECT_EQ(count, 1000);
}

TEST(FastDivisor, MatchesHardwareDivision) {
  Pcg32 rng(5, 6);
  std::vector<uint32_t> divisors(kPrimes.begin(), kPrimes.end());
  for (uint32_t d : {25u, 125u, 3125u, 15625u, 16384u, 16807u, 14641u}) divisors.push_back(d);
  for (uint32_t d : divisors) {
    const FastDivisor div(d);
    std::vector<uint64_t> values = {0, 1, d - 1ull, d, d + 1ull, 0xFFFFFFFFull, 0xFFFFFFFEull,
                                    0x100000000ull, ~0ull, ~0ull - 1};
    for (int i = 0; i < 200; ++i) values.push_back(rng.next_u32());
    for (int i = 0; i < 20; ++i) values.push_back((uint64_t(rng.next_u32()) << 32) | rng.next_u32());
    for (uint64_t a : values) {
      uint64_t q;
      uint32_t r;
      div.div_mod(a, q, r);
      ASSERT_EQ(q, a / d) << a << " / " << d;
      ASSERT_EQ(r, a % d) << a << " % " << d;
    }
  }
}

/// pbrt-v4's RadicalInverse, verbatim arithmetic (hardware division).
float reference_radical_inverse(int base_index, uint64_t a) {
  const int base = kPrimes[base_index];
  const float inv_base = 1.0f / float(base);
  float inv_base_n = 1;
  uint64_t reversed = 0;
  while (a) {
    const uint64_t next = a / base;
    const uint64_t digit = a - next * base;
    reversed = reversed * base + digit;
    inv_base_n *= inv_base;
    a = next;
  }
  return std::min(float(reversed) * inv_base_n, kOneMinusEpsilon);
}

TEST(RadicalInverse, KnownValues) {
  EXPECT_EQ(radical_inverse(0, 0), 0.0f);
  EXPECT_EQ(radical_inverse(0, 1), 0.5f);
  EXPECT_EQ(radical_inverse(0, 2), 0.25f);
  EXPECT_EQ(radical_inverse(0, 3), 0.75f);
  EXPECT_EQ(radical_inverse(0, 6), 0.375f);
  EXPECT_FLOAT_EQ(radical_inverse(1, 1), 1.0f / 3);
  EXPECT_FLOAT_EQ(radical_inverse(1, 2), 2.0f / 3);
  EXPECT_FLOAT_EQ(radical_inverse(1, 3), 1.0f / 9);
  EXPECT_FLOAT_EQ(radical_inverse(1, 5), 2.0f / 3 + 1.0f / 9);
  EXPECT_FLOAT_EQ(radical_inverse(2, 1), 0.2f);
  EXPECT_FLOAT_EQ(radical_inverse(2, 7), 0.4f + 0.04f);
  EXPECT_FLOAT_EQ(radical_inverse(3, 8), 1.0f / 7 + 1.0f / 49);
}

TEST(RadicalInverse, MatchesPbrtLoopBitExactly) {
  Pcg32 rng(11, 12);
  for (int base_index : {0, 1, 2, 3, 4, 10, 57, 500, 999}) {
    for (int i = 0; i < 2000; ++i) {
      // Mix of 32-bit and up-to-48-bit indices (where pbrt's loop cannot overflow).
      uint64_t a = rng.next_u32();
      if (i % 2) a = (a << 16) ^ rng.next_u32();
      ASSERT_EQ(radical_inverse(base_index, a), reference_radical_inverse(base_index, a))
          << "base index " << base_index << " a=" << a;
    }
  }
  // The base-2 bit reversal agrees with the loop over the whole 64-bit range.
  for (uint64_t a : {~0ull, ~0ull - 1, 1ull << 63, (1ull << 63) + 1, 0x123456789abcdefull}) {
    EXPECT_EQ(radical_inverse(0, a), reference_radical_inverse(0, a)) << a;
  }
}

TEST(RadicalInverse, HugeIndicesStayInRange) {
  for (int base_index = 0; base_index < kPrimeTableSize; ++base_index) {
    for (uint64_t a : {~0ull, ~0ull / 3, (1ull << 63) + 12345, 1ull << 52}) {
      const float v = radical_inverse(base_index, a);
      ASSERT_TRUE(in_unit_interval(v)) << base_index << " " << a;
    }
  }
  // Near 2^64 the result still reflects the low digits: RI(a) ~ RI(a mod b^k).
  EXPECT_NEAR(radical_inverse(2, ~0ull), reference_radical_inverse(2, ~0ull % 1220703125ull), 1e-6);
}

TEST(RadicalInverse, InverseRadicalInverseRoundTrips) {
  for (int base : {2, 3}) {
    const int n_digits = base == 2 ? 7 : 5;
    const int scale = base == 2 ? 128 : 243;
    for (int v = 0; v < scale; ++v) {
      const uint64_t index = inverse_radical_inverse(v, base, n_digits);
      ASSERT_LT(index, uint64_t(scale));
      // Reversing index's n_digits digits gives back v.
      uint64_t rev = 0, a = index;
      for (int i = 0; i < n_digits; ++i) {
        rev = rev * base + a % base;
        a /= base;
      }
      ASSERT_EQ(rev, uint64_t(v));
    }
  }
}

// ---------------------------------------------------------------------------
// Randomized radical inverses
// ---------------------------------------------------------------------------

/// pbrt-v4's DigitPermutation + ScrambledRadicalInverse, written out directly.
float reference_scrambled_radical_inverse(int base_index, uint64_t a, uint32_t seed) {
  const int base = kPrimes[base_index];
  const float inv_base = 1.0f / float(base);
  float inv_base_m = 1;
  uint64_t reversed = 0;
  int digit_index = 0;
  while (1 - (base - 1) * inv_base_m < 1) {
    const uint64_t next = a / base;
    const int digit_value = int(a - next * base);
    const auto dseed = static_cast<uint32_t>(hash(base, digit_index, seed));
    reversed = reversed * base + permutation_element(uint32_t(digit_value), uint32_t(base), dseed);
    inv_base_m *= inv_base;
    ++digit_index;
    a = next;
  }
  return std::min(inv_base_m * float(reversed), kOneMinusEpsilon);
}

TEST(ScrambledRadicalInverse, MatchesPbrtConstructionForThirtyTwoBitSeeds) {
  for (uint32_t seed : {0u, 1u, 0xfeedbeefu}) {
    const DigitPermutationTable table(seed);
    Pcg32 rng(seed, 3);
    for (int base_index : {2, 3, 4, 9, 100, 999}) {
      EXPECT_EQ(table.n_digits(base_index), scrambled_digit_count(kPrimes[base_index]));
      for (int i = 0; i < 300; ++i) {
        const uint64_t a = (i % 3 == 0) ? (uint64_t(rng.next_u32()) << 10) : rng.next_u32();
        ASSERT_EQ(scrambled_radical_inverse(base_index, a, table),
                  reference_scrambled_radical_inverse(base_index, a, seed));
      }
    }
  }
}

TEST(ScrambledRadicalInverse, TableRowsArePermutations) {
  const DigitPermutationTable table(0x1234567890ull);  // 64-bit seed path
  for (int base_index : {0, 1, 2, 50, 999}) {
    const int base = kPrimes[base_index];
    const uint16_t* perm = table.permutations(base_index);
    for (int digit = 0; digit < table.n_digits(base_index); ++digit) {
      std::vector<uint16_t> row(perm + digit * base, perm + (digit + 1) * base);
      std::sort(row.begin(), row.end());
      for (int v = 0; v < base; ++v) ASSERT_EQ(row[v], v);
    }
  }
}

// ---------------------------------------------------------------------------
// Halton pixel mapping
// ---------------------------------------------------------------------------

/// The pixel the Halton point with index h falls into in the 2^j x 3^k tile,
/// computed exactly from h's digits: x = reversal of the low j bits, y =
/// reversal of the low k base-3 digits.
glm::ivec2 tile_pixel_of_index(uint64_t h, int j, int k) {
  int x = 0, y = 0;
  uint64_t a = h;
  for (int i = 0; i < j; ++i, a >>= 1) x = x * 2 + int(a & 1);
  a = h;
  for (int i = 0; i < k; ++i, a /= 3) y = y * 3 + int(a % 3);
  return {x, y};
}

TEST(HaltonMapping, BaseScalesFollowPbrt) {
  struct Case {
    int w, h, sx, sy, ex, ey;
  };
  for (const Case& c : {Case{1, 1, 1, 1, 0, 0}, Case{2, 3, 2, 3, 1, 1}, Case{100, 100, 128, 243, 7, 5},
                        Case{1920, 1080, 128, 243, 7, 5}, Case{5, 10, 8, 27, 3, 3}, Case{1, 7, 1, 9, 0, 2}}) {
    const HaltonPixelMapping m(c.w, c.h);
    EXPECT_EQ(m.base_scales(), glm::ivec2(c.sx, c.sy)) << c.w << "x" << c.h;
    EXPECT_EQ(m.base_exponents(), glm::ivec2(c.ex, c.ey));
    EXPECT_EQ(m.stride(), uint64_t(c.sx) * uint64_t(c.sy));
  }
}

TEST(HaltonMapping, EveryPixelSampleLandsInItsPixel) {
  for (glm::ivec2 res : {glm::ivec2(1, 1), glm::ivec2(7, 1), glm::ivec2(1, 50), glm::ivec2(20, 12),
                         glm::ivec2(128, 81), glm::ivec2(300, 200)}) {
    const HaltonPixelMapping m(res.x, res.y);
    const glm::ivec2 e = m.base_exponents();
    std::set<uint64_t> offsets;
    for (int y = 0; y < std::min(res.y, 128); ++y)
      for (int x = 0; x < std::min(res.x, 128); ++x) {
        const uint64_t offset = m.pixel_offset({x, y});
        ASSERT_LT(offset, m.stride());
        offsets.insert(offset);
        for (uint64_t s : std::initializer_list<uint64_t>{0, 1, 5, k2p32 + 3}) {
          const uint64_t h = offset + s * m.stride();
          ASSERT_EQ(tile_pixel_of_index(h, e.x, e.y), glm::ivec2(x, y)) << res.x << "x" << res.y;
        }
      }
    EXPECT_EQ(offsets.size(), size_t(std::min(res.x, 128) * std::min(res.y, 128)));  // injective
  }
  // The tile repeats every 128 pixels (pbrt), also for negative coordinates.
  const HaltonPixelMapping m(1000, 1000);
  EXPECT_EQ(m.pixel_offset({3, 4}), m.pixel_offset({3 + 128, 4 + 256}));
  EXPECT_EQ(m.pixel_offset({-1, -2}), m.pixel_offset({127, 126}));
}

TEST(HaltonSampler, TextbookSequenceOnOnePixelImage) {
  HaltonNoneSampler s(SamplerSetup{SamplerType::HaltonNone, 0, 1, 1});
  for (uint64_t i = 0; i < 50; ++i) {
    s.start_pixel_sample({0, 0}, i);
    EXPECT_EQ(s.halton_index(), i);
    const glm::vec2 p = s.get_pixel2d();
    EXPECT_EQ(p.x, reference_radical_inverse(0, i));
    EXPECT_EQ(p.y, reference_radical_inverse(1, i));
    for (int dim = 2; dim < 12; ++dim) EXPECT_EQ(s.get1d(), reference_radical_inverse(dim, i)) << dim;
  }
}

TEST(HaltonSampler, PixelOffsetIsFractionalPartOfHaltonPoint) {
  HaltonNoneSampler s(SamplerSetup{SamplerType::HaltonNone, 0, 20, 12});
  const glm::ivec2 scale = s.mapping().base_scales();
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 20; ++x)
      for (uint64_t i : {0ull, 1ull, 17ull}) {
        s.start_pixel_sample({x, y}, i);
        const glm::vec2 p = s.get_pixel2d();
        const double gx = double(radical_inverse(0, s.halton_index())) * scale.x;
        const double gy = double(radical_inverse(1, s.halton_index())) * scale.y;
        EXPECT_NEAR(gx, x + p.x, 1e-4);
        EXPECT_NEAR(gy, y + p.y, 1e-4);
      }
}

TEST(HaltonSampler, SixtyFourBitIndexDoesNotWrap) {
  HaltonOwenSampler s(SamplerSetup{SamplerType::HaltonOwen, 1, 3840, 2160});
  const uint64_t stride = s.mapping().stride();
  const uint64_t offset = s.mapping().pixel_offset({1000, 700});
  for (uint64_t i : {k2p32 - 5, k2p32, k2p32 + 7, uint64_t{1} << 40}) {
    s.start_pixel_sample({1000, 700}, i);
    EXPECT_EQ(s.halton_index(), offset + i * stride);
    EXPECT_GT(s.halton_index(), k2p32);
  }
  // Sample i and i + 2^32 are different points (a 32-bit index would alias them).
  for (SamplerType type : kAllTypes) {
    with_sampler(SamplerSetup{type, 3, 3840, 2160}, [&](auto& smp) {
      int same = 0;
      for (uint64_t i = 0; i < 32; ++i) {
        smp.start_pixel_sample({5, 9}, i);
        const glm::vec2 a = smp.get_pixel2d();
        const glm::vec2 a2 = smp.get2d();
        smp.start_pixel_sample({5, 9}, i + k2p32);
        same += a == smp.get_pixel2d();
        same += a2 == smp.get2d();
      }
      EXPECT_EQ(same, 0) << sampler_type_name(type);
    });
  }
}

// ---------------------------------------------------------------------------
// All samplers: range, purity, seeds
// ---------------------------------------------------------------------------

TEST(Samplers, ValuesInUnitIntervalEverywhere) {
  const glm::ivec2 pixels[] = {{0, 0}, {1, 0}, {127, 127}, {128, 5}, {3839, 2159}, {-1, -7}, {1777, 1001}};
  const uint64_t starts[] = {0, 1000, k2p32 - 5, uint64_t{1} << 40, uint64_t{1} << 47};
  for (SamplerType type : kAllTypes) {
    for (glm::ivec2 res : {glm::ivec2(3840, 2160), glm::ivec2(1, 1), glm::ivec2(33, 7)}) {
      with_sampler(SamplerSetup{type, 0x9e3779b97f4a7c15ull, res.x, res.y}, [&](auto& s) {
        for (glm::ivec2 p : pixels)
          for (uint64_t start : starts)
            for (uint64_t i = start; i < start + 10; ++i) {
              s.start_pixel_sample(p, i);
              const glm::vec2 pp = s.get_pixel2d();
              ASSERT_TRUE(in_unit_interval(pp.x) && in_unit_interval(pp.y));
              for (int d = 2; d < 1100; d += 2) {  // through the end of the prime table
                const float u = s.get1d();
                const glm::vec2 v = s.get2d();
                ASSERT_TRUE(in_unit_interval(u)) << sampler_type_name(type) << " dim " << d;
                ASSERT_TRUE(in_unit_interval(v.x) && in_unit_interval(v.y)) << sampler_type_name(type);
              }
              for (int d0 : {995, 998, 999, 1000, 1001, 5000, 1 << 20}) {
                s.start_pixel_sample(p, i, d0);
                ASSERT_TRUE(in_unit_interval(s.get1d()));
                const glm::vec2 v = s.get2d();
                ASSERT_TRUE(in_unit_interval(v.x) && in_unit_interval(v.y));
              }
            }
      });
    }
  }
}

TEST(Samplers, ExtremeRadicalInverseInputsStayBelowOne) {
  // Indices of the form b^k - 1 have all digits b-1: the largest values.
  for (int base_index = 0; base_index < 30; ++base_index) {
    const uint64_t b = uint64_t(kPrimes[base_index]);
    uint64_t a = 1;
    while (a <= (~0ull) / b) {
      a *= b;
      ASSERT_TRUE(in_unit_interval(radical_inverse(base_index, a - 1)));
    }
  }
}

struct Key {
  glm::ivec2 pixel;
  uint64_t sample;
  int dim;
};

/// Value of `dim` for (pixel, sample), via a fresh start at dimension 2 and
/// sequential draws (get2d for even offsets where possible).
template <typename S>
std::vector<float> draw_dims(S& s, glm::ivec2 pixel, uint64_t sample, int n_dims) {
  s.start_pixel_sample(pixel, sample);
  std::vector<float> out;
  const glm::vec2 p = s.get_pixel2d();
  out.push_back(p.x);
  out.push_back(p.y);
  while (int(out.size()) < n_dims) {
    if (out.size() % 4 == 0) {
      out.push_back(s.get1d());
    } else {
      const glm::vec2 v = s.get2d();
      out.push_back(v.x);
      out.push_back(v.y);
    }
  }
  out.resize(n_dims);
  return out;
}

TEST(Samplers, ValuesArePureFunctionsOfPixelSampleDimension) {
  const std::vector<glm::ivec2> pixels = {{0, 0}, {5, 3}, {130, 2}, {640, 479}};
  const std::vector<uint64_t> samples = {0, 1, 2, 63, k2p32 + 1};
  constexpr int kDims = 40;
  for (SamplerType type : kAllTypes) {
    with_sampler(SamplerSetup{type, 17, 1280, 720}, [&](auto& sampler) {
      using S = std::decay_t<decltype(sampler)>;
      // Reference: in order, one sampler.
      std::vector<std::vector<float>> ref;
      for (glm::ivec2 p : pixels)
        for (uint64_t i : samples) ref.push_back(draw_dims(sampler, p, i, kDims));

      // Reverse order, on a copy.
      S copy = sampler;
      for (int pi = int(pixels.size()) - 1; pi >= 0; --pi)
        for (int si = int(samples.size()) - 1; si >= 0; --si)
          ASSERT_EQ(draw_dims(copy, pixels[pi], samples[si], kDims), ref[pi * samples.size() + si]);

      // Interleaved: one dimension at a time, hopping between pixel samples,
      // each restarted at the wanted dimension.
      S hop = sampler;
      for (int d = 2; d < kDims; ++d)
        for (size_t pi = 0; pi < pixels.size(); ++pi)
          for (size_t si = 0; si < samples.size(); ++si) {
            hop.start_pixel_sample(pixels[pi], samples[si], d);
            ASSERT_EQ(hop.get1d(), ref[pi * samples.size() + si][d]) << sampler_type_name(type) << " dim " << d;
          }

      // A freshly built sampler from the same setup agrees too.
      S fresh(SamplerSetup{type, 17, 1280, 720});
      EXPECT_EQ(draw_dims(fresh, pixels[3], samples[4], kDims), ref.back());
      // get_pixel2d does not consume dimensions, wherever it is called.
      fresh.start_pixel_sample(pixels[1], samples[2]);
      const float d2 = fresh.get1d();
      const glm::vec2 pp = fresh.get_pixel2d();
      EXPECT_EQ(d2, ref[1 * samples.size() + 2][2]);
      EXPECT_EQ(pp.x, ref[1 * samples.size() + 2][0]);
      EXPECT_EQ(fresh.get1d(), ref[1 * samples.size() + 2][3]);
    });
  }
}

TEST(Samplers, DeepDimensionsArePureAndDoNotRepeatEarlierOnes) {
  for (SamplerType type : kHaltonTypes) {
    with_sampler(SamplerSetup{type, 5, 64, 64}, [&](auto& s) {
      std::vector<float> low, deep;
      s.start_pixel_sample({3, 4}, 9, 2);
      for (int d = 2; d < 102; ++d) low.push_back(s.get1d());
      s.start_pixel_sample({3, 4}, 9, 1000);
      for (int d = 1000; d < 1100; ++d) deep.push_back(s.get1d());
      int equal = 0;
      for (size_t i = 0; i < low.size(); ++i) equal += low[i] == deep[i];
      EXPECT_LT(equal, 2) << "dims >= 1000 must not wrap to dim 2 (" << sampler_type_name(type) << ")";
      // Reproducible, and dependent on the pixel, the sample and the seed.
      s.start_pixel_sample({3, 4}, 9, 1050);
      EXPECT_EQ(s.get1d(), deep[50]);
      s.start_pixel_sample({3, 5}, 9, 1050);
      EXPECT_NE(s.get1d(), deep[50]);
      s.start_pixel_sample({3, 4}, 10, 1050);
      EXPECT_NE(s.get1d(), deep[50]);
      std::decay_t<decltype(s)> other(SamplerSetup{type, 6, 64, 64});
      other.start_pixel_sample({3, 4}, 9, 1050);
      EXPECT_NE(other.get1d(), deep[50]);
      // Hashed deep dimensions are still uniform.
      double sum = 0;
      int n = 0;
      for (uint64_t i = 0; i < 200; ++i) {
        s.start_pixel_sample({1, 2}, i, 1000);
        for (int d = 0; d < 50; ++d, ++n) sum += s.get1d();
      }
      EXPECT_NEAR(sum / n, 0.5, 5 * 0.2887 / std::sqrt(double(n)));
    });
  }
}

TEST(Samplers, SeedsChangeRandomizedValues) {
  for (SamplerType type :
       {SamplerType::HaltonPermute, SamplerType::HaltonOwen, SamplerType::Independent, SamplerType::SobolOwen}) {
    with_sampler(SamplerSetup{type, 1, 256, 256}, [&](auto& a) {
      std::decay_t<decltype(a)> b(SamplerSetup{type, 2, 256, 256});
      std::decay_t<decltype(a)> c(SamplerSetup{type, uint64_t{1} << 40, 256, 256});
      int same_ab = 0, same_ac = 0, total = 0;
      for (uint64_t i = 0; i < 16; ++i) {
        const auto va = draw_dims(a, {7, 8}, i, 24);
        const auto vb = draw_dims(b, {7, 8}, i, 24);
        const auto vc = draw_dims(c, {7, 8}, i, 24);
        const bool halton = type == SamplerType::HaltonPermute || type == SamplerType::HaltonOwen;
        const int first = halton ? 2 : 0;  // Halton dims 0/1 are unrandomized
        for (int d = first; d < 24; ++d, ++total) {
          same_ab += va[d] == vb[d];
          same_ac += va[d] == vc[d];
        }
      }
      EXPECT_LT(same_ab, total / 20) << sampler_type_name(type);
      EXPECT_LT(same_ac, total / 20) << sampler_type_name(type);
    });
  }
  // halton-none ignores the seed below the prime-table limit, and (as in
  // pbrt) no Halton variant randomizes the pixel offset.
  HaltonNoneSampler n1(SamplerSetup{SamplerType::HaltonNone, 1, 256, 256});
  HaltonNoneSampler n2(SamplerSetup{SamplerType::HaltonNone, 2, 256, 256});
  EXPECT_EQ(draw_dims(n1, {7, 8}, 3, 30), draw_dims(n2, {7, 8}, 3, 30));
  HaltonOwenSampler o1(SamplerSetup{SamplerType::HaltonOwen, 1, 256, 256});
  o1.start_pixel_sample({7, 8}, 3);
  n1.start_pixel_sample({7, 8}, 3);
  EXPECT_EQ(o1.get_pixel2d(), n1.get_pixel2d());
}

TEST(Samplers, DifferentPixelsGetDifferentValues) {
  for (SamplerType type : kAllTypes) {
    with_sampler(SamplerSetup{type, 1, 256, 256}, [&](auto& s) {
      std::set<float> firsts;
      for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
          s.start_pixel_sample({x, y}, 0);
          firsts.insert(s.get1d());
        }
      EXPECT_GT(firsts.size(), 250u) << sampler_type_name(type);
    });
  }
}

TEST(Samplers, MeanIsOneHalf) {
  for (SamplerType type : kAllTypes) {
    with_sampler(SamplerSetup{type, 23, 800, 600}, [&](auto& s) {
      constexpr int kSamples = 4096, kDims = 20;
      double sum = 0, sum_pixel = 0;
      for (uint64_t i = 0; i < kSamples; ++i) {
        s.start_pixel_sample({311, 97}, i);
        const glm::vec2 p = s.get_pixel2d();
        sum_pixel += p.x + p.y;
        for (int d = 0; d < kDims; ++d) sum += s.get1d();
      }
      const double n = double(kSamples) * kDims;
      EXPECT_NEAR(sum / n, 0.5, 5 * 0.2887 / std::sqrt(n)) << sampler_type_name(type);
      EXPECT_NEAR(sum_pixel / (2.0 * kSamples), 0.5, 5 * 0.2887 / std::sqrt(2.0 * kSamples));
    });
  }
}

// ---------------------------------------------------------------------------
// Stratification (exact properties of the Halton construction)
// ---------------------------------------------------------------------------

/// Cell of v in a grid of `bins`. halton-none produces exact rationals on
/// cell edges (e.g. 3/7), which float may round down by a few ulps: `nudge`
/// (in value units) keeps them in their cell. Randomized values essentially
/// never sit on an edge, and a nudge would misfile values just below one.
int cell(float v, int bins, double nudge) {
  return std::min(bins - 1, int(std::floor((double(v) + nudge) * bins)));
}

template <typename S>
constexpr double edge_nudge() {
  return std::is_same_v<S, HaltonNoneSampler> ? 1e-6 : 0.0;
}

/// Whether v lies within two float ulps of a cell edge of a `bins` grid.
bool near_edge(float v, int bins) {
  const double scaled = double(v) * bins;
  const double ulp = double(next_float_up(v) - v) * bins;
  return std::abs(scaled - std::round(scaled)) <= 2 * ulp;
}

/// Consecutive samples [start, start + nx*ny) of one pixel, mapped to a
/// nx x ny grid, must fill every cell exactly once. Digits are exact, but
/// converting them to the nearest float (as pbrt does) can land a value that
/// lies within half an ulp of a cell edge on the other side of it; such a
/// point is given back to the empty neighbour across that edge (at most one
/// per grid), and any other misfit fails.
template <typename S, typename Point>
void expect_one_per_cell(S& s, glm::ivec2 pixel, uint64_t start, int nx, int ny, Point point,
                         const std::string& what, double nudge) {
  std::vector<int> count(size_t(nx) * size_t(ny), 0);
  std::vector<glm::vec2> points;
  for (uint64_t i = start; i < start + uint64_t(nx) * uint64_t(ny); ++i) {
    s.start_pixel_sample(pixel, i);
    points.push_back(point(s));
    const glm::vec2 p = points.back();
    ++count[size_t(cell(p.y, ny, nudge)) * size_t(nx) + size_t(cell(p.x, nx, nudge))];
  }
  int repaired = 0;
  for (const glm::vec2 p : points) {
    const int cx = cell(p.x, nx, nudge), cy = cell(p.y, ny, nudge);
    int& here = count[size_t(cy) * size_t(nx) + size_t(cx)];
    if (here <= 1) continue;
    for (const glm::ivec2 step : {glm::ivec2(1, 0), glm::ivec2(-1, 0), glm::ivec2(0, 1), glm::ivec2(0, -1)}) {
      const int tx = cx + step.x, ty = cy + step.y;
      if (tx < 0 || ty < 0 || tx >= nx || ty >= ny) continue;
      if (!near_edge(step.x != 0 ? p.x : p.y, step.x != 0 ? nx : ny)) continue;
      int& there = count[size_t(ty) * size_t(nx) + size_t(tx)];
      if (there != 0) continue;
      --here;
      ++there;
      ++repaired;
      break;
    }
  }
  const auto bad = std::count_if(count.begin(), count.end(), [](int c) { return c != 1; });
  EXPECT_EQ(bad, 0) << what << " pixel (" << pixel.x << "," << pixel.y << ") start " << start << " grid " << nx
                    << "x" << ny;
  EXPECT_LE(repaired, 1) << what << ": more float rounding at cell edges than chance allows";
}

TEST(Stratification, PixelOffsetsFillTwoThreeGrids) {
  // Samples i of a pixel use Halton indices offset + i*2^j*3^k, so
  // (index >> j) = c + i*3^k and (index / 3^k) = c' + i*2^j: any 2^a*3^b
  // consecutive samples cover 2^a x 3^b cells once each (CRT). Exact for
  // every randomization since pbrt never randomizes dims 0/1. (Starts just
  // below 2^32 are avoided here: there index >> j ends in ~20 one-bits, and
  // rounding the 32+-bit radical inverse to a float can carry it onto the
  // next cell's edge. That is float rounding, not a sampler defect.)
  for (SamplerType type : kHaltonTypes) {
    for (glm::ivec2 res : {glm::ivec2(1920, 1080), glm::ivec2(10, 10), glm::ivec2(1, 1)}) {
      with_sampler(SamplerSetup{type, 77, res.x, res.y}, [&](auto& s) {
        for (glm::ivec2 pixel : {glm::ivec2(0, 0), glm::ivec2(9, 9), glm::ivec2(5, 2)}) {
          if (pixel.x >= res.x || pixel.y >= res.y) continue;
          for (uint64_t start : std::initializer_list<uint64_t>{0, 16, k2p32 + 1000})
            for (glm::ivec2 grid : {glm::ivec2(2, 3), glm::ivec2(4, 9), glm::ivec2(8, 3), glm::ivec2(16, 9),
                                    glm::ivec2(64, 1), glm::ivec2(1, 81)})
              expect_one_per_cell(s, pixel, start, grid.x, grid.y, [](auto& x) { return x.get_pixel2d(); },
                                  std::string(sampler_type_name(type)), 1e-6);  // unrandomized: exact edges
        }
      });
    }
  }
}

TEST(Stratification, LaterDimensionsFillPrimeGrids) {
  // Dims 2,3 (bases 5, 7) and 4,5 (11, 13): the stride 2^j*3^k is coprime to
  // these bases, so any 5^a*7^b consecutive samples stratify dims (2,3) in a
  // 5^a x 7^b grid. Digit permutations and Owen scrambling map elementary
  // intervals bijectively, so this holds exactly for all three variants.
  for (SamplerType type : kHaltonTypes) {
    with_sampler(SamplerSetup{type, 4242, 640, 480}, [&](auto& s) {
      for (glm::ivec2 pixel : {glm::ivec2(0, 0), glm::ivec2(300, 200)}) {
        for (uint64_t start : std::initializer_list<uint64_t>{0, 1000, k2p32 + 1000, 5 * k2p32 - 7}) {
          const auto dims23 = [](auto& x) { return x.get2d(); };
          const auto dims45 = [](auto& x) {
            x.get2d();
            return x.get2d();
          };
          const std::string what(sampler_type_name(type));
          const double nudge = edge_nudge<std::decay_t<decltype(s)>>();
          expect_one_per_cell(s, pixel, start, 25, 1, dims23, what + " dim 2", nudge);
          expect_one_per_cell(s, pixel, start, 1, 49, dims23, what + " dim 3", nudge);
          expect_one_per_cell(s, pixel, start, 5, 7, dims23, what + " dims 2,3", nudge);
          expect_one_per_cell(s, pixel, start, 25, 49, dims23, what + " dims 2,3", nudge);
          expect_one_per_cell(s, pixel, start, 11, 13, dims45, what + " dims 4,5", nudge);
        }
      }
    });
  }
}

// ---------------------------------------------------------------------------
// Bias: randomized QMC estimates average to the true integral
// ---------------------------------------------------------------------------

double smooth_f(double x, double y) { return std::exp(x) * y * y + x * y + std::sin(3 * x * y); }
double smooth_f_integral() {
  // ∫∫ e^x y^2 = (e - 1)/3, ∫∫ xy = 1/4, ∫∫ sin(3xy) = Σ_n (-1)^n 3^(2n+1) / ((2n+1)! (2n+2)^2)
  double s = 0, term_fact = 1;
  for (int n = 0; n < 20; ++n) {
    const int k = 2 * n + 1;
    term_fact = 1;
    for (int i = 2; i <= k; ++i) term_fact *= i;
    s += ((n % 2) ? -1 : 1) * std::pow(3.0, k) / (term_fact * (k + 1) * (k + 1));
  }
  return (std::exp(1.0) - 1) / 3 + 0.25 + s;
}

struct SeedStats {
  double mean, stddev;
};

template <typename S>
SeedStats estimate_over_seeds(SamplerType type, int n_seeds, int n_samples) {
  std::vector<double> estimates;
  for (int seed = 0; seed < n_seeds; ++seed) {
    S s(SamplerSetup{type, uint64_t(seed) * 7919 + 1, 640, 480});
    double sum = 0;
    for (int i = 0; i < n_samples; ++i) {
      s.start_pixel_sample({123, 45}, uint64_t(i));
      const glm::vec2 u = s.get2d();
      sum += smooth_f(u.x, u.y);
    }
    estimates.push_back(sum / n_samples);
  }
  const double mean = std::accumulate(estimates.begin(), estimates.end(), 0.0) / n_seeds;
  double var = 0;
  for (double e : estimates) var += (e - mean) * (e - mean);
  return {mean, std::sqrt(var / (n_seeds - 1))};
}

TEST(Bias, RandomizedHaltonIsUnbiasedOverSeeds) {
  constexpr int kSeeds = 64, kSamples = 256;
  const double truth = smooth_f_integral();
  const SeedStats owen = estimate_over_seeds<HaltonOwenSampler>(SamplerType::HaltonOwen, kSeeds, kSamples);
  const SeedStats perm = estimate_over_seeds<HaltonPermuteSampler>(SamplerType::HaltonPermute, kSeeds, kSamples);
  const SeedStats indep = estimate_over_seeds<IndependentSampler>(SamplerType::Independent, kSeeds, kSamples);
  for (const auto& [name, st] : {std::pair{"halton-owen", owen}, std::pair{"halton-permute", perm},
                                 std::pair{"independent", indep}}) {
    ASSERT_GT(st.stddev, 0.0) << name << ": seeds must change the estimate";
    const double z = (st.mean - truth) / (st.stddev / std::sqrt(double(kSeeds)));
    EXPECT_LT(std::abs(z), 4.0) << name << " mean " << st.mean << " truth " << truth << " sd " << st.stddev;
  }
  // And QMC earns its keep: much less spread than plain Monte Carlo.
  EXPECT_LT(owen.stddev, 0.25 * indep.stddev);
  EXPECT_LT(perm.stddev, 0.25 * indep.stddev);
  // The unrandomized sequence is deterministic but still accurate.
  HaltonNoneSampler none(SamplerSetup{SamplerType::HaltonNone, 0, 640, 480});
  double sum = 0;
  for (int i = 0; i < kSamples; ++i) {
    none.start_pixel_sample({123, 45}, uint64_t(i));
    const glm::vec2 u = none.get2d();
    sum += smooth_f(u.x, u.y);
  }
  EXPECT_NEAR(sum / kSamples, truth, 0.01);
}

// ---------------------------------------------------------------------------
// Dispatch and names
// ---------------------------------------------------------------------------

TEST(SamplerType, ParseAndName) {
  for (SamplerType type : kAllTypes) EXPECT_EQ(parse_sampler_type(sampler_type_name(type)), type);
  EXPECT_EQ(parse_sampler_type("halton-none"), SamplerType::HaltonNone);
  EXPECT_EQ(parse_sampler_type("halton-permute"), SamplerType::HaltonPermute);
  EXPECT_EQ(parse_sampler_type("halton-owen"), SamplerType::HaltonOwen);
  EXPECT_EQ(parse_sampler_type("independent"), SamplerType::Independent);
  EXPECT_EQ(parse_sampler_type("sobol-owen"), SamplerType::SobolOwen);
  EXPECT_EQ(std::size(kAllSamplerTypes), std::size(kAllTypes));
  for (const char* bad : {"", "halton", "Halton-Owen", "halton-owen ", " independent", "owen", "sobol", "random", "sobol_owen",
                          "Sobol-Owen"})
    EXPECT_EQ(parse_sampler_type(bad), std::nullopt) << bad;
  static_assert(parse_sampler_type("halton-permute") == SamplerType::HaltonPermute);
}

TEST(SamplerType, EveryListComesFromTheOneTable) {
  // Every name in the table round-trips, and names are distinct.
  std::set<std::string_view> names;
  for (const NamedValue<SamplerType>& s : kSamplers) {
    EXPECT_EQ(parse_sampler_type(s.name), s.value) << s.name;
    EXPECT_EQ(sampler_type_name(s.value), s.name);
    EXPECT_TRUE(names.insert(s.name).second) << s.name << " twice";
  }
  // kAllSamplerTypes is the table's order, and covers this test's own list.
  ASSERT_EQ(std::size(kAllSamplerTypes), std::size(kSamplers));
  for (size_t i = 0; i < std::size(kSamplers); ++i) EXPECT_EQ(kAllSamplerTypes[i], kSamplers[i].value) << i;
  for (SamplerType type : kAllTypes)
    EXPECT_NE(std::find(std::begin(kAllSamplerTypes), std::end(kAllSamplerTypes), type), std::end(kAllSamplerTypes));
  // The instantiation list has one class per entry, each dispatched to by its type.
  std::vector<std::string> classes;
#define TESSERA_TEST_COLLECT(S) classes.push_back(#S);
  TESSERA_FOR_EACH_SAMPLER(TESSERA_TEST_COLLECT)
#undef TESSERA_TEST_COLLECT
  EXPECT_EQ(classes.size(), std::size(kSamplers));
  EXPECT_EQ(std::set<std::string>(classes.begin(), classes.end()).size(), classes.size());
  // The message's list of choices names each, in the table's order.
  EXPECT_EQ(quoted_choices(kSamplers),
            "\"halton-none\", \"halton-permute\", \"halton-owen\", \"sobol-owen\" or \"independent\"");
}

TEST(WithSampler, DispatchesToTheNamedType) {
  const auto kind = [](auto& s) -> std::string {
    using S = std::decay_t<decltype(s)>;
    if constexpr (std::is_same_v<S, HaltonNoneSampler>) return "halton-none";
    if constexpr (std::is_same_v<S, HaltonPermuteSampler>) return "halton-permute";
    if constexpr (std::is_same_v<S, HaltonOwenSampler>) return "halton-owen";
    if constexpr (std::is_same_v<S, IndependentSampler>) return "independent";
    if constexpr (std::is_same_v<S, SobolOwenSampler>) return "sobol-owen";
    return "?";
  };
  for (SamplerType type : kAllTypes) EXPECT_EQ(with_sampler(SamplerSetup{type, 0, 8, 8}, kind), sampler_type_name(type));
  // void callables work, and the sampler is the one the setup describes.
  float via_dispatch = -1;
  with_sampler(SamplerSetup{SamplerType::HaltonOwen, 9, 8, 8}, [&](auto& s) {
    s.start_pixel_sample({1, 2}, 3);
    via_dispatch = s.get1d();
  });
  HaltonOwenSampler direct(SamplerSetup{SamplerType::HaltonOwen, 9, 8, 8});
  direct.start_pixel_sample({1, 2}, 3);
  EXPECT_EQ(via_dispatch, direct.get1d());
  EXPECT_THROW(with_sampler(SamplerSetup{static_cast<SamplerType>(99), 0, 8, 8}, kind), std::invalid_argument);
}

TEST(WithSampler, TablesAreCachedPerSeed) {
  // Samplers may be built once per tile: the shared tables must not be rebuilt.
  EXPECT_EQ(DigitPermutationTable::shared(5), DigitPermutationTable::shared(5));
  EXPECT_NE(DigitPermutationTable::shared(5), DigitPermutationTable::shared(6));
  EXPECT_EQ(OwenPrefixTable::shared(mix_bits(5)), OwenPrefixTable::shared(mix_bits(5)));
  EXPECT_EQ(OwenFastTable::shared(mix_bits(5)), OwenFastTable::shared(mix_bits(5)));
  EXPECT_NE(OwenFastTable::shared(mix_bits(5)), OwenFastTable::shared(mix_bits(6)));
  EXPECT_EQ(DigitPermutationTable::shared(123)->seed(), 123u);
  // Evicted entries stay valid for their holders, and rebuilt ones agree.
  const auto held = DigitPermutationTable::shared(1000);
  for (uint64_t seed = 2000; seed < 2010; ++seed) (void)DigitPermutationTable::shared(seed);
  const auto rebuilt = DigitPermutationTable::shared(1000);
  for (int base_index : {2, 10, 500})
    for (int i = 0; i < kPrimes[base_index] * held->n_digits(base_index); ++i)
      ASSERT_EQ(held->permutations(base_index)[i], rebuilt->permutations(base_index)[i]);
}

TEST(WithSampler, CopiesShareTablesAcrossThreads) {
  // Per-thread copies, lazily built permutation slices: every thread must see
  // exactly the single-threaded values.
  for (SamplerType type : kAllTypes) {
    with_sampler(SamplerSetup{type, 31337, 512, 512}, [&](auto& prototype) {
      using S = std::decay_t<decltype(prototype)>;
      S reference_sampler(SamplerSetup{type, 31337, 512, 512});
      constexpr int kThreads = 4, kPerThread = 64, kDims = 200;
      std::vector<std::vector<float>> results(kThreads);
      std::vector<std::thread> threads;
      for (int t = 0; t < kThreads; ++t)
        threads.emplace_back([&, t] {
          S local = prototype;
          for (int i = 0; i < kPerThread; ++i) {
            local.start_pixel_sample({t, i}, uint64_t(i));
            for (int d = 2; d < kDims; ++d) results[t].push_back(local.get1d());
          }
        });
      for (auto& th : threads) th.join();
      for (int t = 0; t < kThreads; ++t) {
        size_t k = 0;
        for (int i = 0; i < kPerThread; ++i) {
          reference_sampler.start_pixel_sample({t, i}, uint64_t(i));
          for (int d = 2; d < kDims; ++d, ++k) ASSERT_EQ(results[t][k], reference_sampler.get1d());
        }
      }
    });
  }
}

}  // namespace
}  // namespace tessera
