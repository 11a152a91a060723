// The environment light against Mitsuba 3 (scenes/env-check: a Lambertian
// sphere on a floor, lit by the environment alone; refs/ rendered by
// Mitsuba's `constant` and `envmap` emitters at 16,384 spp, their per-pixel
// standard errors beside them). For a uniform sky, the sky map with its
// small sun, and the map turned by 90°, we require
//   1. each channel's image mean within 1% of Mitsuba's, and
//   2. the per-pixel errors consistent with both renders' variance
//      estimates: R = Σ w (x − r)² / Σ w (v + e²) near 1 (x, v: our pixel
//      mean and its estimated variance from i.i.d. samples; r, e: Mitsuba's
//      value and standard error; w = 1/(r + 0.05)², from the reference only,
//      as in reference_test.cpp), which a shadow or a highlight in the wrong
//      place, or a map read on another grid, would push far above 1.
#include "io/exr_io.h"
#include "io/gltf_loader.h"
#include "render/config_environment.h"
#include "scheduler/render_scene.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace tessera {
namespace {

using nlohmann::json;

constexpr int kSeeds = 48;  ///< i.i.d. 1-spp renders merged per case

struct Case {
  const char* name;
  const char* environment;  ///< the config value
  const char* ref;          ///< refs/<ref>.exr and refs/<ref>.stderr.exr
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class EnvironmentVsMitsuba : public ::testing::TestWithParam<Case> {};

TEST_P(EnvironmentVsMitsuba, MeanWithinOnePercentAndPixelsWithinTheirNoise) {
  const Case c = GetParam();
  const std::string dir = test::source_path("scenes/env-check");
  const Scene scene = load_gltf_file(dir + "/env-check.gltf");
  const RgbImage ref = read_image(dir + "/refs/" + c.ref + ".exr");
  const RgbImage ref_se = read_image(dir + "/refs/" + c.ref + ".stderr.exr");
  RenderConfig cfg = RenderConfig::from_json(json::parse(R"({"width": 96, "height": 96, "spp": 1, "max_depth": 10,
      "threads": 2, "sampler": "independent"})"));
  cfg.set("environment", json::parse(c.environment));
  const std::optional<RgbImage> map = load_environment_map(cfg, dir);
  RenderCallbacks cb;
  if (map) cb.environment = std::make_shared<const PreparedEnvironment>(cfg.environment, *map);
  ArenaPool pool;
  Film merged(cfg.width, cfg.height);
  for (int s = 1; s <= kSeeds; ++s) {
    cfg.seed = uint64_t(s);
    const RenderResult r = render_scene(pool, scene, cfg, cb);
    ASSERT_EQ(r.stats.counters.nonfinite_samples, 0u);
    EXPECT_EQ(r.stats.variant, "lambert+env");
    for (int y = 0; y < cfg.height; ++y)
      for (int x = 0; x < cfg.width; ++x) merged.at(x, y).merge(r.film.at(x, y));
  }
  ASSERT_EQ(ref.width, cfg.width);

  // 1. Means.
  const dvec3 mean = merged.mean_rgb();
  for (int ch = 0; ch < 3; ++ch) {
    double r = 0.0, var = 0.0;
    for (size_t i = 0; i < merged.pixels().size(); ++i) {
      r += ref.rgb[3 * i + size_t(ch)];
      var += merged.pixels()[i].variance_of_mean(ch);
    }
    const double n = double(merged.pixels().size());
    r /= n;
    const double se = std::sqrt(var) / n;
    std::printf("%s channel %d: ours %.6f Mitsuba %.6f (%+.3f%%), standard error %.3f%%\n", c.name, ch, mean[ch], r,
                100.0 * (mean[ch] / r - 1.0), 100.0 * se / r);
    EXPECT_NEAR(mean[ch] / r, 1.0, 0.01) << c.name << " channel " << ch;
    EXPECT_LT(se, 0.003 * r) << "the 1% bound would not be a sharp test";
  }

  // 2. Per-pixel errors against the variance estimates.
  double num = 0.0, den = 0.0;
  std::vector<double> a, b, w;
  for (size_t i = 0; i < merged.pixels().size(); ++i)
    for (int ch = 0; ch < 3; ++ch) {
      const double r = ref.rgb[3 * i + size_t(ch)], e = ref_se.rgb[3 * i + size_t(ch)];
      const double x = merged.pixels()[i].mean(ch), v = merged.pixels()[i].variance_of_mean(ch);
      const double wi = 1.0 / ((r + 0.05) * (r + 0.05));
      a.push_back((x - r) * (x - r));
      b.push_back(v + e * e);
      w.push_back(wi);
      num += wi * a.back();
      den += wi * b.back();
    }
  const double R = num / den;
  double se2 = 0.0;
  for (size_t k = 0; k < a.size(); ++k) se2 += w[k] * w[k] * (a[k] - R * b[k]) * (a[k] - R * b[k]);
  const double se = std::sqrt(se2) / den;
  std::printf("%s: error / claimed variance R = %.3f (se %.3f)\n", c.name, R, se);
  EXPECT_GT(R, 0.8);
  EXPECT_LT(R, 1.25);
  EXPECT_LT(std::abs(R - 1.0), 6.0 * se);
}

INSTANTIATE_TEST_SUITE_P(EnvCheck, EnvironmentVsMitsuba,
                         ::testing::Values(Case{"uniform", "[1, 1, 1]", "uniform"},
                                           Case{"sky", R"({"image": "sky.exr"})", "sky"},
                                           Case{"sky_rotated_90", R"({"image": "sky.exr", "rotation_deg": 90})",
                                                "sky-rot90"}),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace tessera
