// The tile scheduler and tiling: every tile runs exactly once on an arena of
// exactly `threads` slots, counters merge, progress reaches the total,
// cancellation stops between tiles; tiles cover the image exactly once in
// every order. (Run under ThreadSanitizer too: build-tsan.)
#include "scheduler/render_scene.h"
#include "support/test_scenes.h"
#include "scheduler/tile_order.h"
#include "scheduler/tile_scheduler.h"

#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <set>
#include <string_view>
#include <thread>

namespace tessera {
namespace {

ArenaPool& pool() {
  static ArenaPool p;
  return p;
}

TEST(TileScheduler, EveryTileRunsExactlyOnceAndCountersMerge) {
  for (int threads : {1, 2, 3}) {
    for (size_t n : {size_t(0), size_t(1), size_t(5), size_t(300)}) {
      std::vector<std::atomic<int>> runs(n);
      TileScheduler sched(pool());
      const ScheduleResult r = sched.run(n, threads, [&](size_t i, TraceCounters& c) {
        runs[i]++;
        c.camera_rays += i + 1;  // a per-tile signature, summed below
        c.triangle_tests += 2;
      });
      for (size_t i = 0; i < n; ++i) ASSERT_EQ(runs[i].load(), 1) << "tile " << i << " threads " << threads;
      EXPECT_EQ(r.counters.camera_rays, n * (n + 1) / 2);
      EXPECT_EQ(r.counters.triangle_tests, 2 * n);
      ASSERT_EQ(r.tiles.size(), n);
      ASSERT_EQ(r.thread_tiles.size(), size_t(threads));
      size_t total = 0;
      for (size_t t : r.thread_tiles) total += t;
      EXPECT_EQ(total, n);
      for (const TileRecord& rec : r.tiles) {
        EXPECT_GE(rec.thread, 0);
        EXPECT_LT(rec.thread, threads);
      }
      EXPECT_LE(r.threads_used, threads);
      EXPECT_FALSE(r.cancelled);
    }
  }
}

TEST(TileScheduler, OneThreadRunsTilesInListOrderOnOneSlot) {
  std::vector<size_t> order;
  std::set<std::thread::id> ids;
  TileScheduler sched(pool());
  const ScheduleResult r = sched.run(50, 1, [&](size_t i, TraceCounters&) {
    order.push_back(i);  // no lock: one thread must be the only one here
    ids.insert(std::this_thread::get_id());
  });
  ASSERT_EQ(order.size(), 50u);
  for (size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], i);
  EXPECT_EQ(ids.size(), 1u);
  EXPECT_EQ(r.threads_used, 1);
}

TEST(TileScheduler, ArenaHasExactlyTheRequestedSlots) {
  for (int threads : {1, 2, 4}) {
    tbb::task_arena& a = pool().get(threads);
    EXPECT_EQ(a.max_concurrency(), threads);
    EXPECT_EQ(&a, &pool().get(threads)) << "one long-lived arena per thread count";
  }
}

// Exactly `threads` tiles in flight at once, on `threads` slots: each tile
// sleeps 5 ms, long enough for every slot to pick one up, and there are six
// tiles per slot, so a scheduler that ran them one at a time (or on fewer
// slots) shows a lower peak and fewer threads used.
TEST(TileScheduler, AllRequestedSlotsRunTilesConcurrently) {
  for (int threads : {1, 2}) {
    std::atomic<int> in_flight{0}, peak{0};
    TileScheduler sched(pool());
    const ScheduleResult r = sched.run(size_t(6 * threads), threads, [&](size_t, TraceCounters&) {
      const int now = ++in_flight;
      int p = peak.load();
      while (now > p && !peak.compare_exchange_weak(p, now)) {
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      --in_flight;
    });
    EXPECT_EQ(peak.load(), threads);
    EXPECT_EQ(r.threads_used, threads);
  }
}

TEST(TileScheduler, ProgressCountsEveryTileUpToTheTotal) {
  std::mutex mu;
  std::vector<size_t> seen;
  TileScheduler sched(pool());
  sched.run(
      40, 2, [](size_t, TraceCounters&) {},
      [&](size_t done, size_t total) {
        EXPECT_EQ(total, 40u);
        std::lock_guard lock(mu);
        seen.push_back(done);
      });
  ASSERT_EQ(seen.size(), 40u);
  std::sort(seen.begin(), seen.end());
  for (size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], i + 1);
}

TEST(TileScheduler, CancellationStopsBetweenTiles) {
  for (int threads : {1, 2}) {
    CancelToken cancel;
    std::atomic<size_t> ran{0};
    TileScheduler sched(pool());
    const ScheduleResult r = sched.run(
        1000, threads,
        [&](size_t, TraceCounters& c) {
          if (++ran == 10) cancel.cancel();
          c.camera_rays++;
        },
        {}, &cancel);
    EXPECT_TRUE(r.cancelled);
    // Each thread finishes the tile it is on, then stops.
    EXPECT_LE(ran.load(), size_t(10 + threads)) << threads;
    EXPECT_EQ(r.counters.camera_rays, ran.load());
    size_t never_run = 0;
    for (const TileRecord& rec : r.tiles) never_run += rec.thread < 0;
    EXPECT_EQ(never_run, 1000 - ran.load());
  }
}

TEST(TileScheduler, CancelledBeforeStartRunsNothing) {
  CancelToken cancel;
  cancel.cancel();
  size_t ran = 0;
  TileScheduler sched(pool());
  const ScheduleResult r = sched.run(10, 1, [&](size_t, TraceCounters&) { ++ran; }, {}, &cancel);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(ran, 0u);
}

TEST(TileOrder, TilesCoverTheImageExactlyOnceInEveryOrder) {
  for (TileOrder order : {TileOrder::RowMajor, TileOrder::Morton, TileOrder::Spiral}) {
    for (int ts : {1, 7, 8, 32, 100}) {
      for (auto [w, h] : {std::pair{64, 64}, std::pair{37, 5}, std::pair{1, 1}, std::pair{100, 33}}) {
        const std::vector<Tile> tiles = make_tiles(w, h, ts, order);
        EXPECT_EQ(tiles.size(), size_t((w + ts - 1) / ts) * size_t((h + ts - 1) / ts));
        std::vector<int> cover(size_t(w) * size_t(h), 0);
        for (const Tile& t : tiles) {
          ASSERT_LT(t.x0, t.x1);
          ASSERT_LT(t.y0, t.y1);
          EXPECT_LE(t.x1 - t.x0, ts);
          EXPECT_LE(t.y1 - t.y0, ts);
          EXPECT_EQ(t.x0 % ts, 0);
          EXPECT_EQ(t.y0 % ts, 0);
          for (int y = t.y0; y < t.y1; ++y)
            for (int x = t.x0; x < t.x1; ++x) cover[size_t(y) * size_t(w) + size_t(x)]++;
        }
        for (int c : cover) ASSERT_EQ(c, 1) << tile_order_name(order) << " ts " << ts << " " << w << "x" << h;
      }
    }
  }
}

TEST(TileOrder, EveryNameRoundTripsThroughTheTable) {
  std::set<std::string_view> names;
  for (const NamedValue<TileOrder>& o : kTileOrders) {
    EXPECT_EQ(parse_tile_order(o.name), o.value) << o.name;
    EXPECT_EQ(tile_order_name(o.value), o.name);
    EXPECT_TRUE(names.insert(o.name).second) << o.name << " twice";
    EXPECT_EQ(make_tiles(50, 30, 16, o.value).size(), 8u) << o.name;
  }
  EXPECT_EQ(names, (std::set<std::string_view>{"row-major", "morton", "spiral"}));
  for (const char* bad : {"", "Row-Major", "row_major", "random", "spiral "}) EXPECT_EQ(parse_tile_order(bad), std::nullopt) << bad;
  static_assert(parse_tile_order("morton") == TileOrder::Morton);
}

TEST(TileOrder, RowMajorAndSpiralOrders) {
  const std::vector<Tile> rm = make_tiles(64, 64, 16, TileOrder::RowMajor);
  for (size_t i = 0; i < rm.size(); ++i) {
    EXPECT_EQ(rm[i].x0, int(i % 4) * 16);
    EXPECT_EQ(rm[i].y0, int(i / 4) * 16);
  }
  // Spiral: the central tile first, then rings of growing Chebyshev
  // distance from it.
  const std::vector<Tile> sp = make_tiles(80, 80, 16, TileOrder::Spiral);
  EXPECT_EQ(sp[0].x0, 32);
  EXPECT_EQ(sp[0].y0, 32);
  int ring = 0;
  for (const Tile& t : sp) {
    const int r = std::max(std::abs(t.x0 / 16 - 2), std::abs(t.y0 / 16 - 2));
    EXPECT_GE(r, ring);
    ring = r;
  }
  EXPECT_EQ(ring, 2);
  // Morton: the first four tiles are the top-left 2×2 block.
  const std::vector<Tile> mo = make_tiles(64, 64, 16, TileOrder::Morton);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_LT(mo[i].x0, 32);
    EXPECT_LT(mo[i].y0, 32);
  }
}

// render_scene through a cancel token reports the cancellation in the stats.
TEST(Renderer, CancelledRenderSaysSo) {
  const Scene s = test::furnace_box(vec3(0.5f), vec3(1.0f)).load();
  RenderConfig cfg;
  cfg.width = 64;
  cfg.height = 64;
  cfg.spp = {1, 1};
  cfg.tile_size = 8;
  cfg.threads = 2;
  CancelToken cancel;
  RenderCallbacks cb;
  cb.cancel = &cancel;
  cb.progress = [&](size_t done, size_t) {
    if (done >= 3) cancel.cancel();
  };
  const RenderResult r = render_scene(pool(), s, cfg, cb);
  EXPECT_TRUE(r.stats.cancelled);
  EXPECT_LT(r.stats.counters.camera_rays, 64u * 64u);
  EXPECT_EQ(r.stats.tiles, 64u);
}

}  // namespace
}  // namespace tessera
