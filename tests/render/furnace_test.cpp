// Analytic furnace: a closed box whose walls all have albedo ρ and emit Le
// renders Le·Σ_{k=0..d} ρ^k at every pixel for max_depth d.
#include "scheduler/render_scene.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace tessera {
namespace {

struct FurnaceCase {
  float albedo;
  int depth;
};

void PrintTo(const FurnaceCase& c, std::ostream* os) { *os << "albedo " << c.albedo << ", depth " << c.depth; }

class FurnaceTest : public ::testing::TestWithParam<FurnaceCase> {};

TEST_P(FurnaceTest, ImageMeanMatchesGeometricSeries) {
  const FurnaceCase fc = GetParam();
  const float le = 0.5f;
  const Scene scene = test::furnace_box(vec3(fc.albedo), vec3(le)).load();
  RenderConfig cfg;
  cfg.width = 32;
  cfg.height = 32;
  cfg.spp = {4, 4};
  cfg.max_depth = fc.depth;
  cfg.threads = 2;
  ArenaPool pool;
  const RenderResult r = render_scene(pool, scene, cfg);
  double expected = 0.0;
  for (int k = 0; k <= fc.depth; ++k) expected += le * std::pow(double(fc.albedo), k);

  // Mean over pixels and its standard error from the per-pixel variance.
  double mean = 0.0, var_of_mean = 0.0;
  const auto& px = r.film.pixels();
  for (const FilmPixel& p : px) {
    mean += p.mean(1);
    var_of_mean += p.variance_of_mean(1);
  }
  mean /= double(px.size());
  const double se = std::sqrt(var_of_mean) / double(px.size());
  EXPECT_EQ(r.stats.counters.nonfinite_samples, 0u);
  EXPECT_NEAR(mean, expected, 3.0 * se + 1e-9) << "albedo " << fc.albedo << " depth " << fc.depth;
  EXPECT_NEAR(mean / expected, 1.0, 0.005) << "albedo " << fc.albedo << " depth " << fc.depth;
}

/// Readable test names, e.g. "albedo_0_9_depth_5".
std::string furnace_name(const ::testing::TestParamInfo<FurnaceCase>& info) {
  const int tenths = int(std::lround(info.param.albedo * 10.0f));
  return "albedo_" + std::to_string(tenths / 10) + "_" + std::to_string(tenths % 10) + "_depth_" +
         std::to_string(info.param.depth);
}

INSTANTIATE_TEST_SUITE_P(AlbedoAndDepth, FurnaceTest,
                         ::testing::Values(FurnaceCase{0.5f, 0}, FurnaceCase{0.5f, 1}, FurnaceCase{0.5f, 5},
                                           FurnaceCase{0.9f, 0}, FurnaceCase{0.9f, 1}, FurnaceCase{0.9f, 5}),
                         furnace_name);

}  // namespace
}  // namespace tessera
