// Progressive rendering: the pass plan on made-up timings, then real renders
// of a small cornell-bunny: each stopping rule, and the image at a stopping
// point being a pure function of the samples per pixel it holds.
#include "render/error_metrics.h"
#include "io/gltf_loader.h"
#include "scheduler/progressive_plan.h"
#include "scheduler/render_session.h"
#include "scheduler/render_scene.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <iostream>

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

const Scene& cornell() {
  static const Scene s = load_gltf_file(test::source_path("scenes/cornell-bunny.gltf"));
  return s;
}

std::vector<PassRecord> passes_with(std::initializer_list<std::pair<uint64_t, double>> spp_seconds) {
  std::vector<PassRecord> v;
  for (const auto& [spp, s] : spp_seconds) v.push_back({spp, s, 1.0, std::nullopt});
  return v;
}

TEST(ProgressivePlan, PassesAreOneOneTwoFourRounds) {
  RenderConfig c = small_config();
  c.spp = {3, 1};  // a round is 3 samples
  c.target_relmse = 1e-9;
  std::vector<PassRecord> done;
  std::vector<uint64_t> sizes;
  for (int k = 0; k < 5; ++k) {
    const PassDecision d = next_progressive_pass(c, done);
    sizes.push_back(d.samples);
    done.push_back({(done.empty() ? 0 : done.back().spp) + d.samples, double(k + 1), 1.0, std::nullopt});
  }
  EXPECT_EQ(sizes, (std::vector<uint64_t>{3, 3, 6, 12, 24}));
}

TEST(ProgressivePlan, TargetStopsOnceTheEstimateReachesIt) {
  RenderConfig c = small_config();
  c.spp = {1, 1};
  c.target_relmse = 0.5;
  std::vector<PassRecord> done = passes_with({{1, 0.1}, {2, 0.2}});
  done.back().est_relmse = 0.51;
  EXPECT_EQ(next_progressive_pass(c, done).samples, 2u);
  done.back().est_relmse = 0.5;
  const PassDecision d = next_progressive_pass(c, done);
  EXPECT_EQ(d.samples, 0u);
  EXPECT_EQ(d.reason, StopReason::TargetRelmse);
  done.back().est_relmse.reset();  // no estimate yet (1 spp): keep going
  EXPECT_EQ(next_progressive_pass(c, done).samples, 2u);
}

TEST(ProgressivePlan, TimeLimitPredictsTheNextPassFromTheLastOne) {
  RenderConfig c = small_config();
  c.spp = {1, 1};
  c.time_limit_s = 10.0;
  // Last pass: 2 samples in 2 s → the next (4 samples) is predicted at 4 s.
  const auto done = passes_with({{1, 1.0}, {2, 2.0}, {4, 4.0}});
  PassDecision d = next_progressive_pass(c, done);
  EXPECT_EQ(d.samples, 4u);
  EXPECT_DOUBLE_EQ(d.predicted_seconds, 4.0);  // ends at 8 <= 10: runs
  c.time_limit_s = 7.9;
  d = next_progressive_pass(c, done);
  EXPECT_EQ(d.samples, 0u);
  EXPECT_EQ(d.reason, StopReason::TimeLimit);
  // The first pass always runs, whatever the limit.
  c.time_limit_s = 1e-9;
  EXPECT_EQ(next_progressive_pass(c, {}).samples, 1u);
}

TEST(ProgressivePlan, MaxSppCapsInWholeRounds) {
  RenderConfig c = small_config();
  c.spp = {2, 2};
  c.target_relmse = 1e-9;
  c.max_spp = 26;  // 6 whole rounds of 4
  EXPECT_EQ(max_rounds(c), 6u);
  EXPECT_EQ(next_progressive_pass(c, passes_with({{4, 1}, {8, 2}, {16, 3}})).samples, 8u);  // 4 → capped at 2 rounds
  const PassDecision d = next_progressive_pass(c, passes_with({{4, 1}, {8, 2}, {16, 3}, {24, 4}}));
  EXPECT_EQ(d.samples, 0u);
  EXPECT_EQ(d.reason, StopReason::MaxSpp);
}

TEST(ProgressiveRender, PlainRenderIsOnePass) {
  ArenaPool pool;
  const RenderResult r = render_scene(pool, cornell(), small_config());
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
  const RenderResult r = render_scene(pool, cornell(), c);
  ASSERT_EQ(r.stats.stop_reason, StopReason::TargetRelmse);
  ASSERT_GE(r.stats.passes.size(), 2u) << "target too loose to need a second pass";
  EXPECT_LE(*r.stats.passes.back().est_relmse, c.target_relmse);
  EXPECT_GT(*r.stats.passes[r.stats.passes.size() - 2].est_relmse, c.target_relmse);
  const uint64_t n = r.stats.samples_per_pixel;
  EXPECT_EQ(n, r.stats.passes.back().spp);
  EXPECT_EQ(n % 4, 0u) << "whole rounds of the 2x2 strata";

  // The same N samples in one pass, on one thread: the same bits.
  RenderConfig one = c;
  one.threads = 1;
  RenderSession session(pool, cornell(), one);
  (void)session.add_samples(n);
  const FilmDiff d = compare_films(r.film, session.film());
  EXPECT_TRUE(d.identical) << d.reason;

  // Rendering again with the same rule stops at the same point, same bits.
  const RenderResult again = render_scene(pool, cornell(), c);
  EXPECT_EQ(again.stats.samples_per_pixel, n);
  EXPECT_TRUE(compare_films(r.film, again.film).identical);
}

TEST(ProgressiveRender, FirstPassEqualsThePlainRender) {
  ArenaPool pool;
  RenderConfig c = small_config();
  c.spp = {2, 2};
  const RenderResult plain = render_scene(pool, cornell(), c);
  c.target_relmse = 1.0;  // met after the first pass
  const RenderResult prog = render_scene(pool, cornell(), c);
  ASSERT_EQ(prog.stats.passes.size(), 1u);
  EXPECT_EQ(prog.stats.stop_reason, StopReason::TargetRelmse);
  EXPECT_TRUE(compare_films(plain.film, prog.film).identical);
}

TEST(ProgressiveRender, TimeLimitIsRespectedWithinAPass) {
  ArenaPool pool;
  RenderConfig c = small_config();
  c.spp = {1, 1};
  c.time_limit_s = 0.4;
  const RenderResult r = render_scene(pool, cornell(), c);
  const auto& p = r.stats.passes;
  ASSERT_EQ(r.stats.stop_reason, StopReason::TimeLimit);
  ASSERT_GE(p.size(), 3u);
  for (size_t i = 1; i < p.size(); ++i) EXPECT_EQ(p[i].spp, 2 * p[i - 1].spp);
  // The documented rule, worked out here: the total doubles each pass, and a
  // pass starts only if the seconds per sample of the pass just done, times
  // its samples, end it inside the limit; the pass after the last would not.
  const auto predicted_end = [&](size_t done) {  // after passes [0, done), of the next one
    const double prev_end = done >= 2 ? p[done - 2].seconds : 0.0;
    const uint64_t prev_spp = done >= 2 ? p[done - 2].spp : 0;
    const double per_sample = (p[done - 1].seconds - prev_end) / double(p[done - 1].spp - prev_spp);
    return p[done - 1].seconds + per_sample * double(p[done - 1].spp);
  };
  for (size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p[i].spp, uint64_t(1) << i);
  for (size_t i = 1; i < p.size(); ++i) EXPECT_LE(predicted_end(i), c.time_limit_s * (1.0 + 1e-9)) << "pass " << i;
  EXPECT_GT(predicted_end(p.size()), c.time_limit_s);
  EXPECT_EQ(r.stats.samples_per_pixel, p.back().spp);
  // Overrun only by a misprediction of the last pass (timing on a shared machine).
  EXPECT_LT(r.stats.render_seconds, 2.0 * c.time_limit_s);
}

TEST(ProgressiveRender, ReferenceGivesRelMsePerPassAndItFalls) {
  ArenaPool pool;
  RenderConfig c = small_config();
  c.spp = {1, 1};
  c.max_spp = 64;
  RenderConfig ref_cfg = c;
  ref_cfg.spp = {16, 16};
  ref_cfg.seed = 99;
  const RenderResult ref = render_scene(pool, cornell(), ref_cfg);
  const RgbImage ref_img{ref.film.width(), ref.film.height(), ref.film.rgb()};
  c.target_relmse = 1e-12;  // unreachable: max_spp stops it
  RenderCallbacks cb;
  cb.reference = &ref_img;
  const RenderResult r = render_scene(pool, cornell(), c, cb);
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
  EXPECT_THROW((void)render_scene(pool, cornell(), c, cb), InputError);
}

}  // namespace
}  // namespace tessera
