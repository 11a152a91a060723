#include "sampling/owen_scrambling.h"

#include "sampling/table_cache.h"

#include <cstddef>
#include <stdexcept>
#include <vector>

namespace tessera {

std::shared_ptr<const OwenPrefixTable> OwenPrefixTable::shared(uint64_t seed_mix) {
  return cached_table<OwenPrefixTable>(seed_mix);
}

std::shared_ptr<const OwenFastTable> OwenFastTable::shared(uint64_t seed_mix) {
  return cached_table<OwenFastTable>(seed_mix);
}

// --- OwenPrefixTable --------------------------------------------------------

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


// --- OwenFastTable ----------------------------------------------------------

namespace {

/// Fills table[w] for all w < base^digits: the output digits (most
/// significant first) of a nested uniform scramble of w's digits, w's least
/// significant digit being the most significant input digit. One random
/// permutation per tree node, keyed by the node's input prefix.
void fill_nested_scramble(uint16_t* table, uint32_t base, int level, int digits, uint32_t w_low, uint32_t place,
                          uint32_t out_prefix, uint64_t seed) {
  if (level == digits) {
    table[w_low] = static_cast<uint16_t>(out_prefix);
    return;
  }
  const auto node_seed = static_cast<uint32_t>(mix_bits(seed ^ ((uint64_t{w_low} << 8) | uint64_t(level))));
  for (uint32_t d = 0; d < base; ++d)
    fill_nested_scramble(table, base, level + 1, digits, w_low + d * place, place * base,
                         out_prefix * base + permutation_element(d, base, node_seed), seed);
}

}  // namespace

OwenFastTable::OwenFastTable(uint64_t seed_mix) : seed_mix_(seed_mix) {}

void OwenFastTable::build(int dim) const {
  std::lock_guard lock(mutex_);
  if (ready_[dim].load(std::memory_order_relaxed)) return;  // lost the race

  const auto base = static_cast<uint32_t>(kPrimes[dim]);
  const OwenBaseInfo& info = kOwenBaseInfo[dim];
  Dim& out = dims_[dim];
  // Independent streams per (seed, dim): two scramble trees, the shift and tail hashes.
  const uint64_t key = seed_mix_ ^ mix_bits((uint64_t(dim) << 8) | (uint64_t{1} << 40));
  out.alpha = mix_bits(key ^ 0xa0761d6478bd642fULL);
  out.beta = mix_bits(key ^ 0xe7037ed1a0b428dbULL);
  out.tail = info.exact_digits < info.float_digits ? 1 : 0;
  out.scale = info.inv_base_exact;
  for (int g = 0; g < 2 && info.group_digits[g] > 0; ++g) {
    uint32_t size = 1;
    for (int i = 0; i < info.group_digits[g]; ++i) size *= base;
    out.size[g] = static_cast<uint16_t>(size);
    out.magic[g] = FastDivisor(size).magic;
    auto table = std::make_unique<uint16_t[]>(size);
    fill_nested_scramble(table.get(), base, 0, info.group_digits[g], 0, 1, 0, mix_bits(key ^ (0x589965cc75374cc3ULL + g)));
    out.sigma[g] = table.get();
    table_storage_.push_back(std::move(table));
  }
  ready_[dim].store(true, std::memory_order_release);
}

}  // namespace tessera
