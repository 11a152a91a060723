#pragma once
/// The first kPrimeTableSize primes: the bases of the Halton sequence's
/// dimensions (dimension d uses base kPrimes[d]).
#include <array>

namespace tessera {

inline constexpr int kPrimeTableSize = 1000;

namespace detail {
/// Sieve of Eratosthenes up to a bound known to exceed the 1000th prime
/// (7919). It runs at compile time, so the table is constant data and other
/// constexpr tables (e.g. the Halton sampler's divisors) can derive from it.
constexpr std::array<int, kPrimeTableSize> make_prime_table() {
  constexpr int kLimit = 8000;
  std::array<bool, kLimit> composite{};
  std::array<int, kPrimeTableSize> primes{};
  int count = 0;
  for (int n = 2; n < kLimit && count < kPrimeTableSize; ++n) {
    if (composite[n]) continue;
    primes[count++] = n;
    for (int m = n * n; m < kLimit; m += n) composite[m] = true;
  }
  return primes;
}
}  // namespace detail

/// {2, 3, 5, 7, ..., 7919}
inline constexpr std::array<int, kPrimeTableSize> kPrimes = detail::make_prime_table();
static_assert(kPrimes[0] == 2 && kPrimes[1] == 3 && kPrimes[2] == 5 && kPrimes[3] == 7);
static_assert(kPrimes[kPrimeTableSize - 1] == 7919, "sieve bound too small");

}  // namespace tessera
