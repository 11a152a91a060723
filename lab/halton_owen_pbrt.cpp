#include "lab/halton_owen_pbrt.h"

#include "sampling/table_cache.h"

#include <cstddef>

namespace tessera {

std::shared_ptr<const OwenPrefixTable> OwenPrefixTable::shared(uint64_t seed_mix) {
  return cached_table<OwenPrefixTable>(seed_mix);
}

namespace {

/// Iterations of owen_scrambled_radical_inverse's loop for `base`.
int owen_digit_count(int base) {
  const float inv_base = 1.0f / static_cast<float>(base);
  float inv_base_m = 1.0f;
  int n = 0;
  while (1.0f - inv_base_m < 1.0f) {
    ++n;
    inv_base_m *= inv_base;
  }
  return n;
}

/// Fills table[x] for every x whose low `level` digits are fixed (x_low, with
/// `place` = base^level) by walking the remaining levels of the scramble tree:
/// exactly the loop of owen_scrambled_radical_inverse, one node per prefix.
void fill_owen_prefix(uint16_t* table, uint32_t base, int level, int levels, uint32_t x_low,
                      uint32_t place, uint64_t reversed, uint32_t hash) {
  if (level == levels) {
    table[x_low] = static_cast<uint16_t>(reversed);
    return;
  }
  const auto digit_hash = static_cast<uint32_t>(mix_bits(hash ^ reversed));
  for (uint32_t digit = 0; digit < base; ++digit)
    fill_owen_prefix(table, base, level + 1, levels, x_low + digit * place, place * base,
                     reversed * base + permutation_element(digit, base, digit_hash), hash);
}

}  // namespace

OwenPrefixTable::OwenPrefixTable(uint64_t seed_mix) {
  // Plan the levels per dimension, then fill one contiguous allocation.
  size_t total = 0;
  std::array<size_t, kDims> offsets{};
  for (int dim = 2; dim < kDims; ++dim) {
    const auto base = static_cast<uint32_t>(kPrimes[dim]);
    const int max_levels = owen_digit_count(kPrimes[dim]);
    Prefix& prefix = prefixes_[dim];
    uint32_t size = 1;
    while (prefix.levels < max_levels && size * base <= kMaxEntries) {
      size *= base;
      ++prefix.levels;
    }
    if (prefix.levels == 0) continue;
    prefix.size = FastDivisor(size);
    const float inv_base = 1.0f / static_cast<float>(base);
    for (int i = 0; i < prefix.levels; ++i) prefix.inv_base_m *= inv_base;
    offsets[dim] = total;
    total += size;
  }
  storage_ = std::make_unique<uint16_t[]>(total);
  for (int dim = 2; dim < kDims; ++dim) {
    Prefix& prefix = prefixes_[dim];
    if (prefix.levels == 0) continue;
    uint16_t* table = storage_.get() + offsets[dim];
    fill_owen_prefix(table, static_cast<uint32_t>(kPrimes[dim]), 0, prefix.levels, 0, 1, 0,
                     owen_dimension_hash(dim, seed_mix));
    prefix.reversed = table;
  }
}

}  // namespace tessera
