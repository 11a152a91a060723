#pragma once
/// PCG32 (O'Neill 2014, "PCG: A Family of Simple Fast Space-Efficient
/// Statistically Good Algorithms for Random Number Generation"): 64-bit LCG
/// state, XSH-RR output. Chosen because it is tiny (16 bytes, cheap to copy per
/// thread), has 2^63 selectable streams and an O(log n) `advance`, which lets a
/// sampler jump straight to "dimension d" instead of carrying state around.
#include "core/math.h"

#include <algorithm>
#include <cstdint>

namespace tessera {

class Pcg32 {
 public:
  static constexpr uint64_t kDefaultState = 0x853c49e6748fea9bULL;
  static constexpr uint64_t kDefaultStream = 0xda3e39cb94b95bdbULL;
  static constexpr uint64_t kMultiplier = 0x5851f42d4c957f2dULL;

  constexpr Pcg32() = default;
  /// Same convention as O'Neill's pcg32_srandom_r(initstate, initseq).
  constexpr Pcg32(uint64_t init_state, uint64_t stream) { seed(init_state, stream); }

  constexpr void seed(uint64_t init_state, uint64_t stream) {
    state_ = 0u;
    inc_ = (stream << 1u) | 1u;  // the increment must be odd
    next_u32();
    state_ += init_state;
    next_u32();
  }

  constexpr uint32_t next_u32() {
    const uint64_t old = state_;
    state_ = old * kMultiplier + inc_;
    const auto xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31u));
  }

  /// Uniform in [0,1): 32 random bits scaled by 2^-32; the clamp catches the
  /// round-up to 1.0f that happens for the top few values.
  constexpr float next_float() { return std::min(kOneMinusEpsilon, next_u32() * 0x1p-32f); }

  /// Jump ahead by `delta` steps in O(log delta) (Brown, "Random Number
  /// Generation with Arbitrary Stride", 1994). Unsigned arithmetic wraps, so
  /// advance(uint64_t(-n)) steps backwards by n.
  constexpr void advance(uint64_t delta) {
    uint64_t cur_mult = kMultiplier, cur_plus = inc_;
    uint64_t acc_mult = 1u, acc_plus = 0u;
    while (delta > 0) {
      if (delta & 1u) {
        acc_mult *= cur_mult;
        acc_plus = acc_plus * cur_mult + cur_plus;
      }
      cur_plus = (cur_mult + 1u) * cur_plus;
      cur_mult *= cur_mult;
      delta >>= 1u;
    }
    state_ = acc_mult * state_ + acc_plus;
  }

  friend constexpr bool operator==(const Pcg32&, const Pcg32&) = default;

 private:
  uint64_t state_ = kDefaultState;
  uint64_t inc_ = kDefaultStream;
};

}  // namespace tessera
