// The order a round visits the jitter strata: a permutation, and every
// prefix of 4^k samples spread one per 2^k × 2^k block.
#include "render/stratum_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace tessera {
namespace {

TEST(StratumOrder, IsAPermutationOfTheGrid) {
  for (const auto& [x, y] : std::vector<std::pair<int, int>>{{1, 1}, {3, 3}, {4, 4}, {5, 2}, {16, 1}, {1, 7}, {6, 9}}) {
    const std::vector<uint32_t> order = stratum_order(x, y);
    ASSERT_EQ(order.size(), size_t(x * y)) << x << "x" << y;
    EXPECT_EQ(std::set<uint32_t>(order.begin(), order.end()).size(), order.size()) << x << "x" << y;
    EXPECT_LT(*std::max_element(order.begin(), order.end()), uint32_t(x * y));
  }
}

TEST(StratumOrder, PrefixesOfFourToTheKFillEveryBlock) {
  const int n = 8;
  const std::vector<uint32_t> order = stratum_order(n, n);
  for (int k = 0; (1 << (2 * k)) <= n * n; ++k) {
    const int prefix = 1 << (2 * k), block = n >> k;  // 4^k samples, blocks of (n / 2^k)²
    std::set<int> blocks;
    for (int i = 0; i < prefix; ++i) {
      const int sx = int(order[size_t(i)]) % n, sy = int(order[size_t(i)]) / n;
      blocks.insert((sy / block) * (n / block) + sx / block);
    }
    EXPECT_EQ(blocks.size(), size_t(prefix)) << "prefix " << prefix;
  }
}

TEST(StratumOrder, HalfARoundCoversBothHalvesOfAnOddGrid) {
  // 3×3: the first four are the corners, not the top row and a bit.
  const std::vector<uint32_t> order = stratum_order(3, 3);
  const std::set<uint32_t> first4(order.begin(), order.begin() + 4);
  EXPECT_EQ(first4, (std::set<uint32_t>{0, 2, 6, 8}));
}

TEST(StratumOrder, HugeGridsKeepRowMajorOrder) {
  EXPECT_TRUE(stratum_order(1024, 128).empty());
  EXPECT_EQ(stratum_order(256, 256).size(), size_t(kMaxOrderedStrata));
}

}  // namespace
}  // namespace tessera
