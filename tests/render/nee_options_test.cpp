// The two next-event-estimation options change only how direct light is
// estimated, never what is estimated: `nee_at_max_depth: false` (the last
// vertex left to BSDF sampling alone) and `light_samples` > 1 (several
// stratified light samples per vertex) must give the image mean of the
// defaults, and more light samples must give less noise per camera sample.
//
// The scene: a closed grey box with a small emitter on its ceiling, so most
// of each pixel is direct light from a light that BSDF sampling finds only
// now and then (where a wrong MIS weight or light-sample average shows most).
// Renders use the independent sampler with different seeds, so the two
// images compared are independent and their pixels are too: the standard
// error of each mean comes from the film's per-pixel variance.
#include "scheduler/render_scene.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace tessera {
namespace {

Scene lit_box() {
  test::GltfBuilder b;
  const int wall = b.material(vec3(0.5f));
  const int light = b.material(vec3(0.0f), vec3(10.0f));
  b.node(test::box_mesh(b, vec3(-1.0f), vec3(1.0f), wall));  // faces outward; the walls are two-sided Lambertian
  // A 1 × 1 quad just under the ceiling, wound to face down (−y).
  const float y = 0.99f, h = 0.5f;
  b.node(b.mesh({{-h, y, -h}, {h, y, -h}, {h, y, h}, {-h, y, h}}, {0, 1, 2, 0, 2, 3}, light));
  b.perspective_camera(mat4(1.0f), 1.2f);  // at the centre, looking down −z
  return b.load();
}

RenderResult render(const Scene& scene, uint64_t seed, int depth, bool nee_at_max_depth, std::array<int, 2> light_samples,
                    int spp = 4) {
  RenderConfig cfg;
  cfg.width = cfg.height = 32;
  cfg.spp = {spp, spp};
  cfg.max_depth = depth;
  cfg.nee_at_max_depth = nee_at_max_depth;
  cfg.light_samples = light_samples;
  cfg.sampler = SamplerType::Independent;
  cfg.seed = seed;
  cfg.threads = 2;
  ArenaPool pool;
  return render_scene(pool, scene, cfg);
}

/// |a − b| in units of the standard error of the difference, per channel (the largest).
double z_of_difference(const test::FilmMean& a, const test::FilmMean& b) {
  double z = 0.0;
  for (int c = 0; c < 3; ++c) z = std::max(z, std::abs(a.mean[c] - b.mean[c]) / std::hypot(a.stderr_[c], b.stderr_[c]));
  return z;
}

/// The mean over pixels of one sample's variance (green), and the standard
/// error of that mean from the spread of the per-pixel variances.
struct NoisePerSample {
  double mean = 0.0, stderr_ = 0.0;
};
NoisePerSample noise_per_sample(const Film& film) {
  double s = 0.0, s2 = 0.0;
  for (const FilmPixel& p : film.pixels()) {
    const double v = p.sample_variance(1);
    s += v;
    s2 += v * v;
  }
  const double n = double(film.pixels().size());
  const double m = s / n;
  return {m, std::sqrt(std::max(0.0, s2 / n - m * m) / (n - 1.0))};
}

TEST(NeeAtMaxDepth, OffKeepsTheImageMean) {
  const Scene scene = lit_box();
  for (int depth : {1, 3}) {
    SCOPED_TRACE("max_depth " + std::to_string(depth));
    // BSDF sampling alone finds the light now and then: more samples keep its standard error small.
    const RenderResult on = render(scene, 1, depth, true, {1, 1}, 8);
    const RenderResult off = render(scene, 2, depth, false, {1, 1}, 8);
    const test::FilmMean a = test::film_mean(on.film), b = test::film_mean(off.film);
    EXPECT_EQ(off.stats.counters.nonfinite_samples, 0u);
    // The last vertex sent no shadow ray: the option took effect.
    EXPECT_LT(off.stats.counters.shadow_rays, on.stats.counters.shadow_rays);
    EXPECT_GT(a.mean[1], 0.05);  // lit, not black
    std::printf("max_depth %d: nee_at_max_depth true %.5f ± %.5f, false %.5f ± %.5f (z %.2f)\n", depth, a.mean[1],
                a.stderr_[1], b.mean[1], b.stderr_[1], z_of_difference(a, b));
    EXPECT_LT(z_of_difference(a, b), 4.0) << "nee_at_max_depth true " << a.mean[1] << " ± " << a.stderr_[1]
                                          << ", false " << b.mean[1] << " ± " << b.stderr_[1];
  }
}

TEST(LightSamples, TwoByTwoKeepsTheMeanAndLowersTheNoise) {
  const Scene scene = lit_box();
  // Direct light alone (max_depth 1), where a light-sample count wrongly
  // weighed against BSDF sampling shows most; [1,1] at 12×12 spp sends as
  // many shadow rays per pixel as [2,2] at 6×6.
  const RenderResult one = render(scene, 3, 1, true, {1, 1}, 12);
  const RenderResult four = render(scene, 4, 1, true, {2, 2}, 6);
  const test::FilmMean a = test::film_mean(one.film), b = test::film_mean(four.film);
  EXPECT_EQ(four.stats.counters.nonfinite_samples, 0u);
  EXPECT_LT(z_of_difference(a, b), 4.0) << "light_samples [1,1] " << a.mean[1] << " ± " << a.stderr_[1] << ", [2,2] "
                                        << b.mean[1] << " ± " << b.stderr_[1];
  // Four shadow rays per vertex instead of one (per camera sample).
  EXPECT_GT(double(four.stats.counters.shadow_rays) / double(four.stats.counters.camera_rays),
            3.0 * double(one.stats.counters.shadow_rays) / double(one.stats.counters.camera_rays));
  // Per camera sample, four light samples leave less variance than one:
  // lower by more than four standard errors of the difference.
  const NoisePerSample n1 = noise_per_sample(one.film), n4 = noise_per_sample(four.film);
  std::printf("light_samples [1,1] %.5f ± %.5f, [2,2] %.5f ± %.5f (z %.2f); variance per sample %.4f ± %.4f vs %.4f ± %.4f\n",
              a.mean[1], a.stderr_[1], b.mean[1], b.stderr_[1], z_of_difference(a, b), n1.mean, n1.stderr_, n4.mean, n4.stderr_);
  EXPECT_LT(n4.mean + 4.0 * std::hypot(n1.stderr_, n4.stderr_), n1.mean)
      << "variance per sample: [1,1] " << n1.mean << " ± " << n1.stderr_ << ", [2,2] " << n4.mean << " ± " << n4.stderr_;
}

}  // namespace
}  // namespace tessera
