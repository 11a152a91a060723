// The image is a pure function of (scene, config minus scheduling): thread
// count, tile size and tile order change nothing, bit for bit, in every
// pixel's sample sum, sum of squares and count — and the event counters,
// which are sums of per-pixel work, are identical too.
#include "io/gltf_loader.h"
#include "scheduler/render_scene.h"
#include "support/cornell_bunny.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <cstring>

namespace tessera {
namespace {

RenderConfig small_config() {
  RenderConfig c;
  c.width = 64;
  c.height = 64;
  c.spp = {2, 2};
  return c;
}

ArenaPool& pool() {
  static ArenaPool p;
  return p;
}

/// Bitwise comparison of every FilmPixel field (doubles compared as bits,
/// so even −0 vs +0 or a different NaN payload would count as a change).
void expect_identical(const RenderResult& a, const RenderResult& b, const std::string& what) {
  ASSERT_EQ(a.film.width(), b.film.width());
  ASSERT_EQ(a.film.height(), b.film.height());
  size_t differing = 0;
  for (size_t i = 0; i < a.film.pixels().size(); ++i) {
    const FilmPixel& p = a.film.pixels()[i];
    const FilmPixel& q = b.film.pixels()[i];
    const bool same = std::memcmp(p.sum, q.sum, sizeof p.sum) == 0 && std::memcmp(p.sum_sq, q.sum_sq, sizeof p.sum_sq) == 0 &&
                      p.n == q.n;
    if (!same && ++differing <= 3)
      ADD_FAILURE() << what << ": pixel (" << i % size_t(a.film.width()) << ", " << i / size_t(a.film.width())
                    << ") differs: sum " << p.sum[0] << " vs " << q.sum[0] << ", n " << p.n << " vs " << q.n;
  }
  EXPECT_EQ(differing, 0u) << what;
  const TraceCounters& c = a.stats.counters;
  const TraceCounters& d = b.stats.counters;
  EXPECT_EQ(c.camera_rays, d.camera_rays) << what;
  EXPECT_EQ(c.bounce_rays, d.bounce_rays) << what;
  EXPECT_EQ(c.shadow_rays, d.shadow_rays) << what;
  EXPECT_EQ(c.triangle_tests, d.triangle_tests) << what;
  EXPECT_EQ(c.box_tests, d.box_tests) << what;
  EXPECT_EQ(c.hits, d.hits) << what;
  EXPECT_EQ(c.nonfinite_samples, d.nonfinite_samples) << what;
}

TEST(Determinism, ThreadsTileSizesAndOrdersGiveBitIdenticalImages) {
  RenderConfig base = small_config();
  base.threads = 1;
  base.tile_size = 32;
  const RenderResult ref = render_scene(pool(), test::cornell_bunny(), base);
  // Not a trivially identical image: the render really has light and noise.
  ASSERT_GT(ref.film.mean_rgb().x, 0.1);
  ASSERT_EQ(ref.stats.counters.camera_rays, 64u * 64u * 4u);

  for (int threads : {1, 2}) {
    for (int tile : {8, 32, 7}) {
      for (TileOrder order : {TileOrder::RowMajor, TileOrder::Morton, TileOrder::Spiral}) {
        if (threads == 1 && tile == 32 && order == TileOrder::RowMajor) continue;
        if (threads == 1 && order != TileOrder::RowMajor) continue;  // order is moot with one thread, beyond tiles
        RenderConfig c = base;
        c.threads = threads;
        c.tile_size = tile;
        c.tile_order = order;
        const RenderResult r = render_scene(pool(), test::cornell_bunny(), c);
        expect_identical(ref, r,
                         "threads " + std::to_string(threads) + " tile " + std::to_string(tile) + " order " +
                             std::string(tile_order_name(order)));
        if (threads == 2) {
          EXPECT_EQ(r.stats.threads, 2);
        }
      }
    }
  }
}

// Every sampler keeps its values a pure function of (seed, pixel, sample,
// dimension): one thread with big tiles vs two threads with odd tiles.
TEST(Determinism, EverySamplerIsScheduleIndependent) {
  for (SamplerType s : {SamplerType::HaltonNone, SamplerType::HaltonPermute, SamplerType::HaltonOwen,
                        SamplerType::SobolOwen, SamplerType::Independent}) {
    RenderConfig a = small_config();
    a.width = 40;
    a.height = 24;  // not a multiple of any tile size
    a.sampler = s;
    a.seed = 7;
    a.threads = 1;
    a.tile_size = 64;
    RenderConfig b = a;
    b.threads = 2;
    b.tile_size = 5;
    b.tile_order = TileOrder::Spiral;
    expect_identical(render_scene(pool(), test::cornell_bunny(), a), render_scene(pool(), test::cornell_bunny(), b),
                     std::string(sampler_type_name(s)));
  }
}

// The same config twice on the same pool (warm arenas) gives the same image;
// a different seed gives a different one (the comparison can fail).
TEST(Determinism, RepeatableAndSeedSensitive) {
  RenderConfig c = small_config();
  c.threads = 2;
  c.tile_size = 8;
  const RenderResult a = render_scene(pool(), test::cornell_bunny(), c);
  expect_identical(a, render_scene(pool(), test::cornell_bunny(), c), "repeat");
  c.seed = 1;
  const RenderResult b = render_scene(pool(), test::cornell_bunny(), c);
  size_t differing = 0;
  for (size_t i = 0; i < a.film.pixels().size(); ++i) differing += a.film.pixels()[i].sum[0] != b.film.pixels()[i].sum[0];
  EXPECT_GT(differing, a.film.pixels().size() / 2);
}

}  // namespace
}  // namespace tessera
