#include "sampling/owen_scrambling.h"

#include "sampling/table_cache.h"

#include <cstddef>
#include <stdexcept>
#include <vector>

namespace tessera {

std::shared_ptr<const OwenFastTable> OwenFastTable::shared(uint64_t seed_mix) {
  return cached_table<OwenFastTable>(seed_mix);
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
