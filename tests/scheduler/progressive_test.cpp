// Progressive rendering: the pass plan on made-up timings, then real renders
// of a small cornell-bunny: each stopping rule, and the image at a stopping
// point being a pure function of the samples per pixel it holds.
#include "render/error_metrics.h"
#include "io/gltf_loader.h"
#include "scheduler/progressive_plan.h"
#include "scheduler/render_session.h"
#include "scheduler/render_scene.h"
#include "support/cornell_bunny.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <iostream>
#include <map>

namespace tessera {
namespace {

RenderConfig small_config() {
  RenderConfig c;
  c.width = 32;
  c.height = 32;
  c.max_depth = 3;
  c.threads = 2;
  c.tile_size = 8;
  return c;
}

constexpr uint64_t kPixels = 32 * 32;

const Film& empty_film() {
  static const Film f(32, 32);
  return f;
}

/// Passes of a 32×32 render: (samples per pixel, seconds), estimate 1.
std::vector<PassRecord> passes_with(std::initializer_list<std::pair<uint64_t, double>> spp_seconds) {
  std::vector<PassRecord> v;
  for (const auto& [spp, s] : spp_seconds) v.push_back({spp, s, 1.0, std::nullopt, spp * kPixels, kPixels});
  return v;
}

PassPlan plan(const RenderConfig& c, const std::vector<PassRecord>& done) {
  return next_progressive_pass(c, done, empty_film());
}

TEST(ProgressivePlan, PassesAreOneOneTwoFourRounds) {
  RenderConfig c = small_config();
  c.spp = {3, 1};  // a round is 3 samples
  c.target_relmse = 1e-9;
  std::vector<PassRecord> done;
  std::vector<uint64_t> sizes;
  for (int k = 0; k < 5; ++k) {
    const PassPlan d = plan(c, done);
    sizes.push_back(d.uniform);
    EXPECT_EQ(d.samples, d.uniform * kPixels);
    const uint64_t spp = (done.empty() ? 0 : done.back().spp) + d.uniform;
    done.push_back({spp, double(k + 1), 1.0, std::nullopt, spp * kPixels, kPixels});
  }
  EXPECT_EQ(sizes, (std::vector<uint64_t>{3, 3, 6, 12, 24}));
}

TEST(ProgressivePlan, TargetStopsOnceTheMetricReachesIt) {
  RenderConfig c = small_config();
  c.spp = {1, 1};
  c.target_relmse = 0.5;
  std::vector<PassRecord> done = passes_with({{1, 0.1}, {2, 0.2}});
  done.back().est_relmse = 0.5;
  const PassPlan d = plan(c, done);
  EXPECT_TRUE(d.stop());
  EXPECT_EQ(d.reason, StopReason::TargetRelmse);
  // With a reference its relMSE decides, not the estimate.
  done.back().relmse = 0.51;
  EXPECT_FALSE(plan(c, done).stop());
  done.back().relmse = 0.49;
  done.back().est_relmse = 0.9;
  EXPECT_TRUE(plan(c, done).stop());
}

TEST(ProgressivePlan, TargetSizesThePassFromTheFittedCurve) {
  RenderConfig c = small_config();
  c.spp = {1, 1};
  c.target_relmse = 0.1;
  const double goal = 0.99 * 0.1, n16 = 16.0 * kPixels, n32 = 32.0 * kPixels;
  const uint64_t lots = 1000 * kPixels;  // what the passes would take without the rule
  // One pass (16 spp, relMSE 0.3): the steepest fall, 1/N²: 16 · √(0.3 / 0.099) = 27.9 spp, 11.9 more.
  std::vector<PassRecord> done = passes_with({{16, 1.0}});
  done[0].est_relmse = 0.3;
  EXPECT_EQ(budget_samples(c, done, lots, kPixels), uint64_t(std::ceil(n16 * std::sqrt(0.3 / goal) - n16)));
  // Two: relMSE = a·N^−k through (16, 0.3) and (32, 0.12): k = log2(2.5) = 1.32.
  done = passes_with({{16, 1.0}, {32, 2.0}});
  done[0].est_relmse = 0.3;
  done[1].est_relmse = 0.12;
  const double k = std::log(2.5) / std::log(2.0);
  EXPECT_EQ(budget_samples(c, done, lots, kPixels), uint64_t(std::ceil(n32 * std::pow(0.12 / goal, 1.0 / k) - n32)));
  // A slope below 1 is taken as 1 (relMSE falls no slower than Monte
  // Carlo's 1/N short of the reference's own noise): (16, 0.3), (32, 0.25).
  done[1].est_relmse = 0.25;
  EXPECT_EQ(budget_samples(c, done, lots, kPixels), uint64_t(std::ceil(n32 * (0.25 / goal) - n32)));
  // Passes under 10% apart give no slope: 1/N. (30, 0.3), (32, 0.12) would say k = 14.
  std::vector<PassRecord> close = passes_with({{30, 1.0}, {32, 2.0}});
  close[0].est_relmse = 0.3;
  close[1].est_relmse = 0.12;
  EXPECT_EQ(budget_samples(c, close, lots, kPixels), uint64_t(std::ceil(n32 * (0.12 / goal) - n32)));
  // With a reference its relMSE is the metric: the same fit on it.
  done[0].relmse = 0.3;
  done[1].relmse = 0.12;
  EXPECT_EQ(budget_samples(c, done, lots, kPixels), uint64_t(std::ceil(n32 * std::pow(0.12 / goal, 1.0 / k) - n32)));
  // Never more than the pass wanted, never less than an eighth of a sample per pixel.
  EXPECT_EQ(budget_samples(c, done, 100, kPixels), 100u);
  done[1].relmse = 0.0991;
  EXPECT_EQ(budget_samples(c, done, lots, kPixels), kPixels / 8);
}

TEST(ProgressivePlan, TimeLimitSizesThePassToTheTimeLeft) {
  RenderConfig c = small_config();
  c.spp = {1, 1};
  c.time_limit_s = 10.0;
  // Last pass: 2 spp (2048 samples) in 2 s, 1/1024 s a sample.
  const auto done = passes_with({{1, 1.0}, {2, 2.0}, {4, 4.0}});
  PassPlan d = plan(c, done);
  EXPECT_EQ(d.uniform, 4u);  // 4096 samples fit in 0.95 · 6 s = 5836 samples
  EXPECT_DOUBLE_EQ(d.predicted_seconds, 4.0);
  c.time_limit_s = 7.9;  // 0.95 · 3.9 s = 3793 samples: 3 per pixel and 721 pixels one more
  d = plan(c, done);
  EXPECT_EQ(d.samples, 3793u);
  ASSERT_TRUE(d.has_counts());
  EXPECT_EQ(std::count(d.per_pixel.counts.begin(), d.per_pixel.counts.end(), 4u), 721);
  EXPECT_EQ(std::count(d.per_pixel.counts.begin(), d.per_pixel.counts.end(), 3u), 1024 - 721);
  EXPECT_DOUBLE_EQ(d.predicted_seconds, 3793.0 / 1024.0);
  std::vector<int> rows(32, 0);  // the extra samples spread over the image: every row has some
  for (size_t i = 0; i < 1024; ++i) rows[i / 32] += d.per_pixel.counts[i] == 4u;
  EXPECT_GT(*std::min_element(rows.begin(), rows.end()), 12);
  c.time_limit_s = 4.5;  // 0.95 · 0.5 s = 486 samples: half the pixels take one
  d = plan(c, done);
  EXPECT_EQ(d.samples, 486u);
  EXPECT_EQ(d.per_pixel.active, 486u);
  c.time_limit_s = 4.2;  // 0.2 s left, under 5% of the limit: not worth a pass
  d = plan(c, done);
  EXPECT_TRUE(d.stop());
  EXPECT_EQ(d.reason, StopReason::TimeLimit);
  // The first pass always runs, one sample per pixel whatever the round.
  c.time_limit_s = 1e-9;
  c.spp = {4, 4};
  EXPECT_EQ(plan(c, {}).uniform, 1u);
}

TEST(ProgressivePlan, MaxSppCapsThePass) {
  RenderConfig c = small_config();
  c.spp = {2, 2};
  c.target_relmse = 1e-9;
  c.max_spp = 26;
  EXPECT_EQ(max_samples_per_pixel(c), 26u);
  EXPECT_EQ(plan(c, passes_with({{4, 1}, {8, 2}, {16, 3}})).uniform, 10u);  // 16 → capped at 10
  const PassPlan d = plan(c, passes_with({{4, 1}, {8, 2}, {16, 3}, {26, 4}}));
  EXPECT_TRUE(d.stop());
  EXPECT_EQ(d.reason, StopReason::MaxSpp);
}

TEST(ProgressiveRender, PlainRenderIsOnePass) {
  ArenaPool pool;
  const RenderResult r = render_scene(pool, test::cornell_bunny(), small_config());
  EXPECT_FALSE(r.stats.progressive);
  ASSERT_EQ(r.stats.passes.size(), 1u);
  EXPECT_EQ(r.stats.passes[0].spp, 9u);
  EXPECT_EQ(r.stats.stop_reason, StopReason::Complete);
  ASSERT_TRUE(r.stats.est_relmse.has_value());
  EXPECT_GT(*r.stats.est_relmse, 0.0);
  ASSERT_TRUE(r.stats.est_efficiency().has_value());
  EXPECT_NEAR(*r.stats.est_efficiency(), 1.0 / (*r.stats.est_relmse * r.stats.render_seconds), 1e-9);
  EXPECT_EQ(r.stats.relmse_epsilon, kRelMseEpsilon);
}

TEST(ProgressiveRender, TargetReachedStopsAndImageIsAPureFunctionOfSpp) {
  ArenaPool pool;
  RenderConfig c = small_config();
  c.spp = {2, 2};
  c.target_relmse = 0.02;
  const RenderResult r = render_scene(pool, test::cornell_bunny(), c);
  ASSERT_EQ(r.stats.stop_reason, StopReason::TargetRelmse);
  ASSERT_GE(r.stats.passes.size(), 2u) << "target too loose to need a second pass";
  EXPECT_LE(*r.stats.passes.back().est_relmse, c.target_relmse);
  EXPECT_GT(*r.stats.passes[r.stats.passes.size() - 2].est_relmse, c.target_relmse);
  const uint64_t n = r.stats.samples_per_pixel;
  EXPECT_EQ(n, r.stats.passes.back().spp);

  // Each pixel's samples in one pass, on one thread: the same bits.
  RenderConfig one = c;
  one.threads = 1;
  RenderSession session(pool, test::cornell_bunny(), one);
  (void)session.add_samples(r.film.samples_taken());
  const FilmDiff d = compare_films(r.film, session.film());
  EXPECT_TRUE(d.identical) << d.reason;

  // Rendering again with the same rule stops at the same point, same bits.
  const RenderResult again = render_scene(pool, test::cornell_bunny(), c);
  EXPECT_EQ(again.stats.samples_per_pixel, n);
  EXPECT_TRUE(compare_films(r.film, again.film).identical);
}

TEST(ProgressiveRender, FirstPassEqualsThePlainRender) {
  ArenaPool pool;
  RenderConfig c = small_config();
  c.spp = {2, 2};
  const RenderResult plain = render_scene(pool, test::cornell_bunny(), c);
  c.target_relmse = 1.0;  // met after the first pass
  const RenderResult prog = render_scene(pool, test::cornell_bunny(), c);
  ASSERT_EQ(prog.stats.passes.size(), 1u);
  EXPECT_EQ(prog.stats.stop_reason, StopReason::TargetRelmse);
  EXPECT_TRUE(compare_films(plain.film, prog.film).identical);
}

/// A clock that moves only when a tile finishes, by `per_sample` seconds for
/// each sample the tile took (×`slow` from pass `slow_from` on): the time
/// rule on exact, repeatable timings. One render thread, so tiles finish in turn.
struct FakeClock {
  double per_sample = 0.0;
  double slow = 1.0;
  size_t slow_from = SIZE_MAX;
  double now = 0.0;
  double longest_tile = 0.0;
  std::map<std::pair<int, int>, uint64_t> taken;  // per tile, samples so far
  const std::vector<PassRecord>* passes = nullptr;

  void attach(RenderCallbacks& cb, const std::vector<PassRecord>& done) {
    passes = &done;
    cb.clock = [this] { return now; };
    cb.tile_done = [this](const Tile& t, const Film& film) {
      uint64_t n = 0;
      for (int y = t.y0; y < t.y1; ++y)
        for (int x = t.x0; x < t.x1; ++x) n += film.samples_taken()[size_t(y * film.width() + x)];
      uint64_t& before = taken[{t.x0, t.y0}];
      const double seconds = double(n - before) * per_sample * (passes->size() >= slow_from ? slow : 1.0);
      before = n;
      now += seconds;
      longest_tile = std::max(longest_tile, seconds);
    };
  }
};

TEST(ProgressiveRender, TimeLimitIsUsedAndNotOverrun) {
  ArenaPool pool;
  for (const double limit : {1.0, 2.0, 5.0, 10.0}) {
    RenderConfig c = small_config();
    c.threads = 1;
    c.spp = {4, 4};
    c.time_limit_s = limit;
    RenderCallbacks cb;
    FakeClock clock;
    // One round (16 spp) takes twice the limit: the first pass must be smaller than a round.
    clock.per_sample = 2.0 * limit / double(16 * kPixels);
    std::vector<PassRecord> seen;
    cb.pass_done = [&](const PassRecord& p) { seen.push_back(p); };
    clock.attach(cb, seen);
    const RenderResult r = render_scene(pool, test::cornell_bunny(), c, cb);
    EXPECT_EQ(r.stats.stop_reason, StopReason::TimeLimit) << limit;
    EXPECT_GE(r.stats.render_seconds, 0.9 * limit) << limit;
    EXPECT_LE(r.stats.render_seconds, limit) << limit;
    EXPECT_EQ(r.stats.tiles_cut, 0u) << "exact timings: every pass predicted right";
    EXPECT_LT(r.stats.samples_per_pixel, 16u);
  }
}

TEST(ProgressiveRender, APassThatRunsLongIsCutAtTheLimitWithinATile) {
  ArenaPool pool;
  RenderConfig c = small_config();
  c.threads = 1;
  c.spp = {1, 1};
  c.time_limit_s = 4.0;
  RenderCallbacks cb;
  FakeClock clock;
  clock.per_sample = 0.1 / double(kPixels);  // 0.1 s per sample per pixel…
  clock.slow = 5.0;                          // …until pass 4, which runs 5× slower than predicted
  clock.slow_from = 4;
  std::vector<PassRecord> seen;
  cb.pass_done = [&](const PassRecord& p) { seen.push_back(p); };
  clock.attach(cb, seen);
  const RenderResult r = render_scene(pool, test::cornell_bunny(), c, cb);
  EXPECT_EQ(r.stats.stop_reason, StopReason::TimeLimit);
  EXPECT_GT(r.stats.tiles_cut, 0u);
  EXPECT_GT(r.stats.render_seconds, c.time_limit_s);
  EXPECT_LE(r.stats.render_seconds, c.time_limit_s + clock.longest_tile);
  // The tiles it cut keep the passes before: counts differ, so the EXR says them.
  EXPECT_LT(r.stats.spp_min, r.stats.spp_max);
  // A pixel of each count holds its own first samples: the same bits as it
  // alone rendered with that many in one pass.
  RenderSession session(pool, test::cornell_bunny(), c);
  const std::vector<uint32_t>& taken = r.film.samples_taken();
  for (const auto it : {std::min_element(taken.begin(), taken.end()), std::max_element(taken.begin(), taken.end())}) {
    const size_t i = size_t(it - taken.begin());
    const int x = int(i % 32), y = int(i / 32);
    Film alone(32, 32);
    TraceCounters counters;
    session.integrator().render_tile(Tile{x, y, x + 1, y + 1}, alone, counters, 0, taken[i]);
    EXPECT_EQ(std::memcmp(&alone.at(x, y), &r.film.at(x, y), sizeof(FilmPixel)), 0) << "pixel " << x << "," << y;
  }
}

TEST(ProgressiveRender, ReferenceGivesRelMsePerPassAndItFalls) {
  ArenaPool pool;
  RenderConfig c = small_config();
  c.spp = {1, 1};
  c.max_spp = 64;
  RenderConfig ref_cfg = c;
  ref_cfg.spp = {16, 16};
  ref_cfg.seed = 99;
  const RenderResult ref = render_scene(pool, test::cornell_bunny(), ref_cfg);
  const RgbImage ref_img{ref.film.width(), ref.film.height(), ref.film.rgb()};
  c.target_relmse = 1e-12;  // unreachable: max_spp stops it
  RenderCallbacks cb;
  cb.reference = &ref_img;
  const RenderResult r = render_scene(pool, test::cornell_bunny(), c, cb);
  EXPECT_EQ(r.stats.stop_reason, StopReason::MaxSpp);
  EXPECT_EQ(r.stats.samples_per_pixel, 64u);
  ASSERT_EQ(r.stats.passes.size(), 7u);  // 1 2 4 8 16 32 64
  for (const PassRecord& p : r.stats.passes) ASSERT_TRUE(p.relmse.has_value());
  // From 2 to 64 spp relMSE falls by more than the 32× of independent
  // samples (the default sampler converges faster than 1/spp): over seeds
  // 1–10 (reference seeds 100–109) 60–77×, mean 67, sd 6; 45–90 is about
  // 3.5 sd either side.
  const double fall = *r.stats.passes[1].relmse / *r.stats.passes.back().relmse;
  std::cout << "[ figure   ] relMSE fall from 2 to 64 spp: " << fall << std::endl;
  EXPECT_GT(fall, 45.0);
  EXPECT_LT(fall, 90.0);
  ASSERT_TRUE(r.stats.relmse && r.stats.mse);
  EXPECT_DOUBLE_EQ(*r.stats.relmse, *r.stats.passes.back().relmse);

  RgbImage wrong{16, 32, std::vector<float>(16 * 32 * 3, 0.0f)};
  cb.reference = &wrong;
  EXPECT_THROW((void)render_scene(pool, test::cornell_bunny(), c, cb), InputError);
}

}  // namespace
}  // namespace tessera
