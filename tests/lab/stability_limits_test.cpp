// Limits: max_depth 0, 1 and 10,000; 2^20 samples on one pixel; sample
// indices past 2^32; sample dimensions past the prime table; images of
// width/height 1, 7 and 8192; more threads than tiles.
#include "sampling/sampler.h"
#include "support/stability_report.h"

namespace tessera::stability {
namespace {

void expect_pass(const LimitResult& r) {
  report(r.row());
  EXPECT_TRUE(r.pass) << r.what << ": " << r.figure;
}

TEST(StabilityLimits, DepthZeroOneAndTenThousand) {
  const std::vector<LimitResult> rs = depth_limits();
  ASSERT_EQ(rs.size(), 4u);
  for (const LimitResult& r : rs) expect_pass(r);
}

TEST(StabilityLimits, TwoToTheTwentySamplesOnOnePixel) { expect_pass(spp_on_one_pixel(20)); }

TEST(StabilityLimits, SampleIndicesPastTwoToThe32DoNotWrap) { expect_pass(sample_index_wrap()); }

TEST(StabilityLimits, SampleIndexFromAHugeImageCoordinate) {
  // The Halton index is offset(pixel) + index · stride in 64 bits: a sample
  // index of 2^40 at the last pixel of a 65536² film stays distinct.
  const SamplerSetup setup{SamplerType::HaltonOwen, 0, 65536, 65536};
  HaltonOwenSampler a(setup), b(setup);
  a.start_pixel_sample(glm::ivec2(65535, 65535), uint64_t(1) << 40);
  b.start_pixel_sample(glm::ivec2(65535, 65535), 0);
  EXPECT_GT(a.halton_index(), uint64_t(1) << 40) << "no 32-bit wrap";
  int equal = 0;
  for (int d = 0; d < 16; ++d) equal += a.get1d() == b.get1d();
  EXPECT_LT(equal, 3);
}

TEST(StabilityLimits, DimensionsPastThePrimeTable) { expect_pass(deep_dimensions()); }

TEST(StabilityLimits, ImageSizes) {
  for (const LimitResult& r : image_sizes()) {
    report(r.row());
    // Each size renders every pixel with its 4 samples and no non-finite one;
    // the tiniest images are too noisy for a tight closed-form check.
    EXPECT_NE(r.figure.find("all pixels 4 samples"), std::string::npos) << r.what;
    EXPECT_TRUE(r.pass) << r.what << ": " << r.figure;
  }
}

TEST(StabilityLimits, MoreThreadsThanTiles) { expect_pass(threads_over_tiles()); }

}  // namespace
}  // namespace tessera::stability
