// pbrt-v4's exact Owen scramble (lab/halton_owen_pbrt.h): the prefix tables
// give the reference loop's bits, and seed 0 gives pbrt's per-dimension hash.
#include "lab/halton_owen_pbrt.h"

#include "core/hash.h"
#include "core/pcg32.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace tessera {
namespace {

TEST(OwenScrambledRadicalInverse, PrefixTableIsBitIdenticalToReference) {
  for (uint64_t seed : {0ull, 7ull, 0xabcdef0123456789ull}) {
    const uint64_t seed_mix = mix_bits(seed);
    const OwenPrefixTable table(seed_mix);
    Pcg32 rng(seed, 99);
    int tabulated = 0;
    for (int dim = 2; dim < OwenPrefixTable::kDims; ++dim) {
      const OwenPrefixTable::Prefix* prefix = table.prefix(dim);
      if (prefix == nullptr) continue;
      ++tabulated;
      const uint32_t h = owen_dimension_hash(dim, seed_mix);
      for (int i = 0; i < 300; ++i) {
        uint64_t a = rng.next_u32();
        if (i % 3 == 1) a = (a << 20) | rng.next_u32();  // 64-bit division path
        if (i < 10) a = uint64_t(i);
        ASSERT_EQ(owen_scrambled_radical_inverse(dim, a, h, *prefix), owen_scrambled_radical_inverse(dim, a, h))
            << "dim " << dim << " a " << a;
      }
    }
    EXPECT_EQ(tabulated, OwenPrefixTable::kDims - 2);
    EXPECT_EQ(table.prefix(0), nullptr);
    EXPECT_EQ(table.prefix(OwenPrefixTable::kDims), nullptr);
  }
}

TEST(OwenScrambledRadicalInverse, SeedZeroIsPbrtHash) {
  // Seed 0 gives pbrt-v4's per-dimension hash MixBits(1 + (dim << 4)).
  for (int dim : {2, 3, 77, 999}) EXPECT_EQ(owen_dimension_hash(dim, mix_bits(0)), uint32_t(mix_bits(1 + (dim << 4))));
}

}  // namespace
}  // namespace tessera
