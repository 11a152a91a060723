#include "halton_sampler.h"

#include <algorithm>
#include <cstdint>
#include <mutex>
#include <utility>
#include <vector>

namespace tessera {

namespace {

/// x with a*x = 1 (mod n), for coprime a and n (extended Euclid).
uint64_t multiplicative_inverse(int64_t a, int64_t n) {
  int64_t old_r = a, r = n, old_s = 1, s = 0;
  while (r != 0) {
    const int64_t q = old_r / r;
    const int64_t next_r = old_r - q * r;
    old_r = r;
    r = next_r;
    const int64_t next_s = old_s - q * s;
    old_s = s;
    s = next_s;
  }
  const int64_t x = old_s % n;
  return static_cast<uint64_t>(x < 0 ? x + n : x);
}

int positive_mod(int a, int n) {
  const int m = a % n;
  return m < 0 ? m + n : m;
}

/// Keeps the tables of the few most recently requested keys alive (a render
/// uses one seed; tests cycle through several). Building under the lock is
/// deliberate: concurrent first requests for a key wait for one build.
template <typename Table>
std::shared_ptr<const Table> cached_table(uint64_t key) {
  constexpr size_t kCapacity = 4;
  static std::mutex mutex;
  static std::vector<std::pair<uint64_t, std::shared_ptr<const Table>>> recent;  // most recent first
  std::lock_guard lock(mutex);
  auto it = std::find_if(recent.begin(), recent.end(), [key](const auto& e) { return e.first == key; });
  if (it == recent.end()) {
    if (recent.size() == kCapacity) recent.pop_back();
    recent.emplace(recent.begin(), key, std::make_shared<const Table>(key));
  } else {
    std::rotate(recent.begin(), it, it + 1);
  }
  return recent.front().second;
}

}  // namespace

std::shared_ptr<const DigitPermutationTable> DigitPermutationTable::shared(uint64_t seed) {
  return cached_table<DigitPermutationTable>(seed);
}

std::shared_ptr<const OwenPrefixTable> OwenPrefixTable::shared(uint64_t seed_mix) {
  return cached_table<OwenPrefixTable>(seed_mix);
}

int scrambled_digit_count(int base) {
  const float inv_base = 1.0f / static_cast<float>(base);
  float inv_base_m = 1.0f;
  int n_digits = 0;
  while (1.0f - static_cast<float>(base - 1) * inv_base_m < 1.0f) {
    ++n_digits;
    inv_base_m *= inv_base;
  }
  return n_digits;
}

// --- DigitPermutationTable --------------------------------------------------

DigitPermutationTable::DigitPermutationTable(uint64_t seed) : seed_(seed) {
  for (int i = 0; i < kPrimeTableSize; ++i)
    n_digits_[i] = static_cast<uint8_t>(scrambled_digit_count(kPrimes[i]));
}

const uint16_t* DigitPermutationTable::build(int base_index) const {
  std::lock_guard lock(mutex_);
  if (const uint16_t* p = slices_[base_index].load(std::memory_order_relaxed)) return p;  // lost the race

  const int base = kPrimes[base_index];
  const int n_digits = n_digits_[base_index];
  auto perm = std::make_unique<uint16_t[]>(static_cast<size_t>(n_digits) * static_cast<size_t>(base));
  // pbrt hashes (int base, int digitIndex, uint32_t seed); seeds that fit in
  // 32 bits are hashed the same way, so their permutations match pbrt-v4's.
  const bool seed32 = seed_ <= 0xFFFFFFFFu;
  for (int digit_index = 0; digit_index < n_digits; ++digit_index) {
    const uint64_t dseed = seed32 ? hash(base, digit_index, static_cast<uint32_t>(seed_))
                                  : hash(base, digit_index, seed_);
    for (int digit_value = 0; digit_value < base; ++digit_value)
      perm[digit_index * base + digit_value] = static_cast<uint16_t>(permutation_element(
          static_cast<uint32_t>(digit_value), static_cast<uint32_t>(base), static_cast<uint32_t>(dseed)));
  }
  const uint16_t* p = perm.get();
  storage_[base_index] = std::move(perm);
  slices_[base_index].store(p, std::memory_order_release);
  return p;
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

// --- HaltonPixelMapping -----------------------------------------------------

HaltonPixelMapping::HaltonPixelMapping(int width, int height) {
  const int resolution[2] = {width, height};
  for (int i = 0; i < 2; ++i) {
    const int base = (i == 0) ? 2 : 3;
    int scale = 1, exponent = 0;
    while (scale < std::min(resolution[i], kMaxResolution)) {
      scale *= base;
      ++exponent;
    }
    base_scales_[i] = scale;
    base_exponents_[i] = exponent;
  }
  stride_ = static_cast<uint64_t>(base_scales_.x) * static_cast<uint64_t>(base_scales_.y);
  // 2^j and 3^k are coprime, so each is invertible modulo the other.
  mult_inverse_[0] = multiplicative_inverse(base_scales_.y, base_scales_.x);
  mult_inverse_[1] = multiplicative_inverse(base_scales_.x, base_scales_.y);
}

uint64_t HaltonPixelMapping::pixel_offset(glm::ivec2 pixel) const {
  if (stride_ <= 1) return 0;
  // Halton index h lands in tile pixel x iff its low j base-2 digits, reversed,
  // spell x (h = rev2(x) mod 2^j), and likewise h = rev3(y) mod 3^k; the CRT
  // combines both congruences into one h mod 2^j*3^k.
  const int px = positive_mod(pixel.x, kMaxResolution);
  const int py = positive_mod(pixel.y, kMaxResolution);
  const uint64_t dim_offset_x = inverse_radical_inverse(static_cast<uint64_t>(px), 2, base_exponents_.x);
  const uint64_t dim_offset_y = inverse_radical_inverse(static_cast<uint64_t>(py), 3, base_exponents_.y);
  uint64_t index = dim_offset_x * (stride_ / static_cast<uint64_t>(base_scales_.x)) * mult_inverse_[0];
  index += dim_offset_y * (stride_ / static_cast<uint64_t>(base_scales_.y)) * mult_inverse_[1];
  return index % stride_;
}

}  // namespace tessera
