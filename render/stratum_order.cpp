#include "render/stratum_order.h"

namespace tessera {
namespace {

int bits_for(int n) {
  int b = 0;
  while ((1 << b) < n) ++b;
  return b;
}

uint32_t reverse_bits(uint32_t v, int bits) {
  uint32_t r = 0;
  for (int i = 0; i < bits; ++i) r |= ((v >> i) & 1u) << (bits - 1 - i);
  return r;
}

}  // namespace

std::vector<uint32_t> stratum_order(int x_strata, int y_strata) {
  const uint32_t n = uint32_t(x_strata) * uint32_t(y_strata);
  std::vector<uint32_t> order;
  if (n > uint32_t(kMaxOrderedStrata)) return order;
  order.reserve(n);
  const int bx = bits_for(x_strata), by = bits_for(y_strata), bits = bx + by;
  for (uint32_t k = 0; k < (1u << bits); ++k) {
    // Morton code m = reversed k; its bits alternate x, y from the lowest,
    // the longer axis's extra bits on top.
    const uint32_t m = reverse_bits(k, bits);
    uint32_t x = 0, y = 0;
    int ix = 0, iy = 0;
    for (int i = 0; i < bits; ++i) {
      const bool to_x = ix < bx && (iy >= by || i % 2 == 0);
      const uint32_t bit = (m >> i) & 1u;
      if (to_x) x |= bit << ix++;
      else y |= bit << iy++;
    }
    if (x < uint32_t(x_strata) && y < uint32_t(y_strata)) order.push_back(x + uint32_t(x_strata) * y);
  }
  return order;
}

}  // namespace tessera
