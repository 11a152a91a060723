// Analytic furnace: a closed box whose walls all have albedo ρ and emit Le
// renders Le·Σ_{k=0..d} ρ^k at every pixel for max_depth d.
#include "scheduler/render_scene.h"
#include "support/furnace_cases.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tessera {
namespace {

using test::FurnaceCase;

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
  const test::FilmMean m = test::film_mean(r.film);
  const double mean = m.mean[1], se = m.stderr_[1];
  EXPECT_EQ(r.stats.counters.nonfinite_samples, 0u);
  EXPECT_NEAR(mean, expected, 3.0 * se + 1e-9) << "albedo " << fc.albedo << " depth " << fc.depth;
  EXPECT_NEAR(mean / expected, 1.0, 0.005) << "albedo " << fc.albedo << " depth " << fc.depth;
}

INSTANTIATE_TEST_SUITE_P(AlbedoAndDepth, FurnaceTest, ::testing::ValuesIn(test::furnace_cases({0.5f, 0.9f}, {0, 1, 5})),
                         test::furnace_case_name<1>);

}  // namespace
}  // namespace tessera
