// Adaptive sampling: the per-pixel plan on made-up films, then real renders
// of a small cornell-bunny: the same image for any threads, tile size and
// tile order; each pixel's samples the same values as its own uniform
// render; pixels stopped only below the threshold; counts in the stats and
// the EXR's spp channel.
#include "render/error_metrics.h"
#include "io/exr_io.h"
#include "io/gltf_loader.h"
#include "scheduler/adaptive_plan.h"
#include "scheduler/render_scene.h"
#include "scheduler/render_session.h"
#include "support/cornell_bunny.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tessera {
namespace {

/// A 5×5 film whose pixels each hold `values` (the same for the three channels).
Film film_of(const std::vector<float>& values) {
  Film f(5, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) {
      for (float v : values) f.at(x, y).add(vec3(v));
      f.taken_at(x, y) = uint32_t(values.size());
    }
  return f;
}

void set_pixel(Film& f, int x, int y, const std::vector<float>& values) {
  f.at(x, y) = FilmPixel{};
  for (float v : values) f.at(x, y).add(vec3(v));
  f.taken_at(x, y) = uint32_t(values.size());
}

/// Relative standard error of the mean of `values` (ε 0.01), worked out
/// here rather than by the code under test.
double relative_error(const std::vector<float>& values) {
  double m = 0.0;
  for (float v : values) m += v;
  m /= double(values.size());
  double ss = 0.0;
  for (float v : values) ss += (v - m) * (v - m);
  const double var_of_mean = ss / double(values.size() - 1) / double(values.size());
  return std::sqrt(var_of_mean / (m * m + 0.01));
}

AdaptiveSpec spec(double threshold, uint64_t min_spp, uint64_t max_spp) {
  AdaptiveSpec a;
  a.threshold = threshold;
  a.min_spp = min_spp;
  a.max_spp = max_spp;
  return a;
}

TEST(AdaptivePlan, PixelsBelowMinSppTakeWhatTheyLack) {
  const Film f = film_of({0.5f, 0.5f});
  const AdaptivePass p = plan_adaptive_pass(f, spec(0.1, 6, 64), 4, 64);  // min 6 → 8, two rounds of 4
  for (uint32_t c : p.counts) EXPECT_EQ(c, 6u);
  EXPECT_EQ(p.samples, 25u * 6u);
  EXPECT_EQ(p.active, 25u);
}

TEST(AdaptivePlan, FlatPixelsStop) {
  const AdaptivePass p = plan_adaptive_pass(film_of({0.5f, 0.5f, 0.5f, 0.5f}), spec(0.1, 4, 64), 1, 64);
  EXPECT_EQ(p.samples, 0u);
  EXPECT_EQ(p.converged, 25u);
}

TEST(AdaptivePlan, ANoisyPixelKeepsItsNeighboursSampling) {
  Film f = film_of({0.5f, 0.5f, 0.5f, 0.5f});
  const std::vector<float> noisy{1.0f, 0.0f, 1.0f, 0.0f};
  set_pixel(f, 1, 1, noisy);
  ASSERT_GT(relative_error(noisy), 0.1 * 2.0);  // needs more than doubling: the pass doubles
  const AdaptivePass p = plan_adaptive_pass(f, spec(0.1, 4, 64), 1, 64);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) {
      const bool near = x <= 2 && y <= 2;  // the 3×3 block around (1, 1)
      EXPECT_EQ(p.counts[size_t(y * 5 + x)], near ? 4u : 0u) << x << "," << y;
    }
  EXPECT_EQ(p.active, 9u);
  EXPECT_EQ(p.converged, 16u);
}

TEST(AdaptivePlan, APixelTakesTheSamplesItsErrorPredictsInWholeRounds) {
  Film f = film_of({0.5f, 0.5f, 0.5f, 0.5f});
  const std::vector<float> noisy{0.6f, 0.4f, 0.6f, 0.4f};
  set_pixel(f, 4, 4, noisy);
  const double e = relative_error(noisy);
  // Threshold e / 1.2: 4 · 1.2² − 4 = 1.76 more samples → 2 rounds of 1, or 1 round of 2.
  EXPECT_EQ(plan_adaptive_pass(f, spec(e / 1.2, 4, 64), 1, 64).counts[24], 2u);
  EXPECT_EQ(plan_adaptive_pass(f, spec(e / 1.2, 4, 64), 2, 64).counts[24], 2u);
  // e / 1.5: 4 · 2.25 − 4 = 5 → capped at doubling, 4.
  EXPECT_EQ(plan_adaptive_pass(f, spec(e / 1.5, 4, 64), 1, 64).counts[24], 4u);
  // Never past the cap: 4 held, cap 6.
  EXPECT_EQ(plan_adaptive_pass(f, spec(e / 1.5, 4, 6), 1, 6).counts[24], 2u);
}

TEST(AdaptivePlan, ShrinkKeepsProportions) {
  Film f = film_of({0.5f, 0.5f, 0.5f, 0.5f});
  set_pixel(f, 0, 0, {1.0f, 0.0f, 1.0f, 0.0f});
  AdaptivePass p = plan_adaptive_pass(f, spec(0.1, 4, 64), 1, 64);
  ASSERT_EQ(p.samples, 16u);  // 4 pixels of the corner's 3×3 block, 4 each
  shrink_pass(p, 8);
  EXPECT_EQ(p.samples, 8u);
  EXPECT_EQ(p.counts[0], 2u);
  EXPECT_EQ(p.counts[6], 2u);
}

RenderConfig adaptive_config() {
  RenderConfig c;
  c.width = 32;
  c.height = 32;
  c.max_depth = 3;
  c.threads = 2;
  c.tile_size = 8;
  c.spp = {2, 2};
  c.adaptive = spec(0.08, 8, 256);
  return c;
}

TEST(AdaptiveRender, TheImageDoesNotDependOnThreadsTilesOrOrder) {
  ArenaPool pool;
  const RenderResult base = render_scene(pool, test::cornell_bunny(), adaptive_config());
  ASSERT_EQ(base.stats.stop_reason, StopReason::Converged);
  ASSERT_LT(base.stats.spp_min, base.stats.spp_max) << "no pixel went past another: nothing adaptive to compare";
  struct Variant {
    int threads, tile_size;
    TileOrder order;
  };
  for (const Variant v : {Variant{1, 8, TileOrder::RowMajor}, Variant{2, 5, TileOrder::Morton},
                          Variant{2, 32, TileOrder::Spiral}, Variant{1, 3, TileOrder::Spiral}}) {
    RenderConfig c = adaptive_config();
    c.threads = v.threads;
    c.tile_size = v.tile_size;
    c.tile_order = v.order;
    const RenderResult r = render_scene(pool, test::cornell_bunny(), c);
    const FilmDiff d = compare_films(base.film, r.film);
    EXPECT_TRUE(d.identical) << v.threads << " threads, tile " << v.tile_size << ": " << d.reason;
    EXPECT_EQ(base.film.samples_taken(), r.film.samples_taken());
  }
}

TEST(AdaptiveRender, EachPixelHoldsItsOwnFirstSamples) {
  ArenaPool pool;
  const RenderConfig c = adaptive_config();
  const RenderResult r = render_scene(pool, test::cornell_bunny(), c);
  RenderConfig one = c;
  one.threads = 1;
  one.adaptive = AdaptiveSpec{};
  RenderSession session(pool, test::cornell_bunny(), one);
  // A pixel with the fewest samples, one with the most, and one of a partial round (none here: whole rounds).
  const std::vector<uint32_t>& taken = r.film.samples_taken();
  const size_t lo = size_t(std::min_element(taken.begin(), taken.end()) - taken.begin());
  const size_t hi = size_t(std::max_element(taken.begin(), taken.end()) - taken.begin());
  for (const size_t i : {lo, hi, size_t(17 * 32 + 13)}) {
    const int x = int(i % 32), y = int(i / 32);
    Film alone(32, 32);
    TraceCounters counters;
    session.integrator().render_tile(Tile{x, y, x + 1, y + 1}, alone, counters, 0, taken[i]);
    const FilmPixel& a = alone.at(x, y);
    const FilmPixel& b = r.film.at(x, y);
    EXPECT_EQ(a.n, b.n) << "pixel " << x << "," << y;
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_EQ(a.sum[ch], b.sum[ch]) << "pixel " << x << "," << y;
      EXPECT_EQ(a.sum_sq[ch], b.sum_sq[ch]) << "pixel " << x << "," << y;
    }
  }
}

TEST(AdaptiveRender, PixelsStopOnlyBelowTheThresholdOrAtTheCap) {
  ArenaPool pool;
  const RenderConfig c = adaptive_config();
  const RenderResult r = render_scene(pool, test::cornell_bunny(), c);
  size_t at_cap = 0, below = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const FilmPixel& p = r.film.at(x, y);
      double s = 0.0;
      for (int ch = 0; ch < 3; ++ch) {
        const double m = p.sum[ch] / double(p.n);
        const double var = (p.sum_sq[ch] - double(p.n) * m * m) / double(p.n - 1);
        s += std::max(0.0, var) / double(p.n) / (m * m + 0.01);
      }
      const double e = std::sqrt(s / 3.0);
      const uint32_t n = r.film.samples_taken()[size_t(y * 32 + x)];
      if (n >= c.adaptive.max_spp) ++at_cap;
      else {
        EXPECT_LE(e, c.adaptive.threshold * (1.0 + 1e-9)) << "pixel " << x << "," << y << " stopped at " << n;
        ++below;
      }
      EXPECT_EQ(n % 4, 0u) << "whole rounds of the 2x2 strata";
      EXPECT_GE(n, c.adaptive.min_spp);
    }
  EXPECT_GT(below, 0u);
  // The stats say the same.
  EXPECT_EQ(r.stats.spp_min, *std::min_element(r.film.samples_taken().begin(), r.film.samples_taken().end()));
  EXPECT_EQ(r.stats.spp_max, *std::max_element(r.film.samples_taken().begin(), r.film.samples_taken().end()));
  double sum = 0.0;
  for (uint32_t n : r.film.samples_taken()) sum += n;
  EXPECT_DOUBLE_EQ(r.stats.spp_mean, sum / 1024.0);
}

TEST(AdaptiveRender, UnderATimeLimitTheFirstPassIsOneSamplePerPixel) {
  RenderConfig c = adaptive_config();
  c.time_limit_s = 1e-9;  // nothing but the first pass fits
  ArenaPool pool;
  const RenderResult r = render_scene(pool, test::cornell_bunny(), c);
  ASSERT_EQ(r.stats.passes.size(), 1u);
  EXPECT_EQ(r.stats.stop_reason, StopReason::TimeLimit);
  EXPECT_EQ(r.stats.spp_min, 1u);
  EXPECT_EQ(r.stats.spp_max, 1u);
}

TEST(AdaptiveRender, TheExrCarriesTheSampleCounts) {
  ArenaPool pool;
  const RenderResult r = render_scene(pool, test::cornell_bunny(), adaptive_config());
  const std::vector<ChannelPlane> extra = r.film.extra_channels();
  const auto spp = std::find_if(extra.begin(), extra.end(), [](const ChannelPlane& p) { return p.name == "spp"; });
  ASSERT_NE(spp, extra.end());
  for (size_t i = 0; i < 1024; ++i) EXPECT_EQ(spp->values[i], float(r.film.samples_taken()[i]));
  // A uniform render has no such channel: its count is in the stats.
  RenderConfig plain = adaptive_config();
  plain.adaptive = AdaptiveSpec{};
  const RenderResult u = render_scene(pool, test::cornell_bunny(), plain);
  for (const ChannelPlane& p : u.film.extra_channels()) EXPECT_NE(p.name, "spp");
}

}  // namespace
}  // namespace tessera
