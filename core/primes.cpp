#include "primes.h"

namespace tessera {
namespace {

/// Sieve of Eratosthenes up to a bound known to exceed the 1000th prime
/// (7919); run at compile time, so the table is plain constant data.
constexpr std::array<int, kPrimeTableSize> make_primes() {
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

constexpr std::array<int, kPrimeTableSize> kPrimeTable = make_primes();
static_assert(kPrimeTable[0] == 2 && kPrimeTable[1] == 3 && kPrimeTable[2] == 5);
static_assert(kPrimeTable[kPrimeTableSize - 1] == 7919, "sieve bound too small");

}  // namespace

constinit const std::array<int, kPrimeTableSize> kPrimes = kPrimeTable;

}  // namespace tessera
