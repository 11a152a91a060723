#pragma once
/// The order a pixel's samples visit the spp grid's X·Y jitter strata within
/// a round. Sample s lands in stratum order[s mod X·Y]: a whole round visits
/// every stratum once in any order, but a pass may end inside a round (a
/// time limit, a relMSE target, adaptive sampling), and then the strata it
/// did visit should be spread over the pixel rather than be its top rows.
/// The order is the bit-reversed Morton order of the grid (padded to powers
/// of two, cells outside skipped): every prefix of 4^k samples holds one
/// sample in each 2^k × 2^k block, as a (0,2)-sequence does.
#include <cstdint>
#include <vector>

namespace tessera {

/// Stratum index (column + X · row) of each position in the round. Empty for
/// grids of more than kMaxOrderedStrata strata, which keep row-major order
/// (the table would cost more memory than such a grid's partial rounds are worth).
[[nodiscard]] std::vector<uint32_t> stratum_order(int x_strata, int y_strata);
inline constexpr int kMaxOrderedStrata = 1 << 16;

}  // namespace tessera
