#include "sampling/halton_sampler.h"

#include "sampling/table_cache.h"

#include <cstdint>
#include <mutex>
#include <utility>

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

}  // namespace

std::shared_ptr<const DigitPermutationTable> DigitPermutationTable::shared(uint64_t seed) {
  return cached_table<DigitPermutationTable>(seed);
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
  y_scale_divisor_ = FastDivisor(static_cast<uint32_t>(base_scales_.y));
  // Halton index h lands in tile pixel x iff its low j base-2 digits, reversed,
  // spell x (h = rev2(x) mod 2^j), and likewise h = rev3(y) mod 3^k; the CRT
  // combines both congruences into one h mod 2^j*3^k, a sum of one term per
  // coordinate. 2^j and 3^k are coprime, so each is invertible modulo the other.
  const uint64_t mult_inverse_x = multiplicative_inverse(base_scales_.y, base_scales_.x);
  const uint64_t mult_inverse_y = multiplicative_inverse(base_scales_.x, base_scales_.y);
  for (int p = 0; p < kMaxResolution; ++p) {
    const uint64_t dim_offset_x = inverse_radical_inverse(static_cast<uint64_t>(p), 2, base_exponents_.x);
    const uint64_t dim_offset_y = inverse_radical_inverse(static_cast<uint64_t>(p), 3, base_exponents_.y);
    x_terms_[p] = static_cast<uint32_t>(dim_offset_x * (stride_ / static_cast<uint64_t>(base_scales_.x)) * mult_inverse_x % stride_);
    y_terms_[p] = static_cast<uint32_t>(dim_offset_y * (stride_ / static_cast<uint64_t>(base_scales_.y)) * mult_inverse_y % stride_);
  }
}

}  // namespace tessera
