#pragma once
/// The first kPrimeTableSize primes: the bases of the Halton sequence's
/// dimensions (dimension d uses base kPrimes[d]).
#include <array>

namespace tessera {

inline constexpr int kPrimeTableSize = 1000;

/// {2, 3, 5, 7, ..., 7919}. Defined in primes.cpp (computed by a compile-time
/// sieve there, so the sieve is not re-evaluated in every translation unit).
extern const std::array<int, kPrimeTableSize> kPrimes;

}  // namespace tessera
