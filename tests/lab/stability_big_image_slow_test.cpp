// An 8192x8192 render at 1 spp of a tiny scene (the furnace box) runs in
// bounded memory: peak RSS (getrusage) stays within the film plus a fixed
// overhead. Label "slow"; it needs ~4 GB.
#include "support/stability_report.h"

namespace tessera::stability {
namespace {

TEST(StabilityBigImage, EightK) {
  const LimitResult r = big_image(8192);
  report(r.row());
  EXPECT_TRUE(r.pass) << r.figure;
}

}  // namespace
}  // namespace tessera::stability
