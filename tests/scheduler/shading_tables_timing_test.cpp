// The shading tables a scene needs (the GGX albedo table) are built with its
// accel, before the timed render: a metal-rough scene's first render_seconds
// does not carry a one-off table build. This file is its own process, so the
// table is unbuilt when the first test starts.
#include "scheduler/render_scene.h"
#include "scheduler/render_session.h"
#include "scheduler/arena_pool.h"
#include "shading/bsdf_albedo.h"
#include "shading/bsdf_sheen.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace tessera {
namespace {

/// The inward box of furnace_box(), its walls of one material with a
/// light-emitting metal-rough or Lambertian surface.
Scene lit_box(bool metal_rough) {
  test::GltfBuilder b;
  const int m = metal_rough
                    ? b.material_json({{"pbrMetallicRoughness",
                                        {{"baseColorFactor", {0.8, 0.8, 0.8, 1.0}}, {"metallicFactor", 1.0},
                                         {"roughnessFactor", 0.4}}},
                                       {"emissiveFactor", {0.5, 0.5, 0.5}}})
                    : b.material(vec3(0.8f), vec3(0.5f));
  const std::vector<vec3> p = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                               {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  const std::vector<uint32_t> idx = {0, 1, 2, 0, 2, 3, 4, 7, 6, 4, 6, 5, 0, 4, 5, 0, 5, 1,
                                     3, 2, 6, 3, 6, 7, 0, 3, 7, 0, 7, 4, 1, 5, 6, 1, 6, 2};
  b.node(b.mesh(p, idx, m));
  b.perspective_camera(mat4(1.0f), 1.0f);
  return b.load();
}

RenderConfig small_config() {
  RenderConfig cfg;
  cfg.width = cfg.height = 32;
  cfg.spp = {1, 1};
  cfg.max_depth = 3;
  cfg.threads = 1;
  return cfg;
}

TEST(ShadingTables, BuiltWithTheAccelNotInTheTimedRender) {
  ASSERT_FALSE(SpecularAlbedo::built()) << "another test in this process built the table first";
  ArenaPool pool;
  const Scene lambert = lit_box(false);
  const Scene metal = lit_box(true);
  {
    const RenderSession lambert_session(pool, lambert, small_config());
    EXPECT_FALSE(SpecularAlbedo::built()) << "a Lambertian scene needs no GGX table";
  }
  {
    const RenderSession metal_session(pool, metal, small_config());
    EXPECT_TRUE(SpecularAlbedo::built()) << "the metal-rough scene's build did not build its table";
    EXPECT_FALSE(SheenAlbedo::built()) << "a scene without sheen needs no sheen table";
  }
  test::GltfBuilder b;
  b.node(test::box_mesh(b, vec3(-1.0f), vec3(1.0f),
                        b.material_json({{"extensions", {{"KHR_materials_sheen", {{"sheenColorFactor", {1, 1, 1}}}}}}})));
  const Scene sheen = b.load();
  {
    const RenderSession sheen_session(pool, sheen, small_config());
    EXPECT_TRUE(SheenAlbedo::built()) << "the sheen scene's build did not build its table";
  }
}

// The same from the outside, in a process of its own (ctest runs each test
// alone): the table's build shows in the first metal-rough render's
// build_seconds, and its render_seconds stays within half that build of the
// later renders' (a table built inside the timed loop would add all of it).
TEST(ShadingTables, FirstMetalRoughRenderBillsTheTableToItsBuild) {
  if (SpecularAlbedo::built()) GTEST_SKIP() << "the table was built by an earlier test in this process; ctest runs this test alone";
  ArenaPool pool;
  const Scene metal = lit_box(true);
  const RenderResult first = render_scene(pool, metal, small_config());
  double later_render = 1e9, later_build = 1e9;
  for (int i = 0; i < 3; ++i) {
    const RenderResult r = render_scene(pool, metal, small_config());
    later_render = std::min(later_render, r.stats.render_seconds);
    later_build = std::min(later_build, r.stats.build_seconds);
  }
  const double table_seconds = first.stats.build_seconds - later_build;
  EXPECT_GT(table_seconds, 0.005) << "the first build did not include the table build";
  EXPECT_LT(first.stats.render_seconds, later_render + 0.5 * table_seconds)
      << "first render " << first.stats.render_seconds << " s, later " << later_render << " s, table " << table_seconds
      << " s";
}

}  // namespace
}  // namespace tessera
