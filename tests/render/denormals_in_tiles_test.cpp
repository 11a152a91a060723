// Tiles render with flush-to-zero and denormals-are-zero set (core/denormals.h),
// and the thread that called render_tile gets its own floating-point mode
// back afterwards (render threads belong to TBB's pool).
//
// What FTZ/DAZ does is seen in the image: a double-sided emitter covers the
// left of the frame and lights a dark wall behind it. With an emission of
// 2^-130 (a denormal) the emitter itself must come out exactly 0 (DAZ); with
// 2^-120 (normal) the emitter shows 2^-120 but the wall it lights, ~2^-127,
// must come out exactly 0 (FTZ). The same scene with the emission scaled by
// 2^64, an exact scaling of every product, shows what those pixels hold
// without the flush: nonzero.
#include "render/path_integrator.h"
#include "scheduler/prepared_scene.h"
#include "scheduler/render_scene.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>
#include <xmmintrin.h>

#include <cmath>
#include <limits>

namespace tessera {
namespace {

constexpr unsigned kFtz = 0x8000, kDaz = 0x0040;
constexpr int kSize = 16;

Scene emitter_before_wall(double emission) {
  test::GltfBuilder b;
  const int wall = b.material(vec3(0.01f));
  const int light = b.material_json({{"pbrMetallicRoughness",
                                      {{"baseColorFactor", {0.0, 0.0, 0.0, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}},
                                     {"emissiveFactor", {emission, emission, emission}},
                                     {"doubleSided", true}});
  // The wall at z = −2 facing the camera; the emitter at z = −1 over the left half of the view.
  b.node(b.mesh({{-4, -4, -2}, {4, -4, -2}, {4, 4, -2}, {-4, 4, -2}}, {0, 1, 2, 0, 2, 3}, wall));
  b.node(b.mesh({{-2, -2, -1}, {0, -2, -1}, {0, 2, -1}, {-2, 2, -1}}, {0, 1, 2, 0, 2, 3}, light));
  b.perspective_camera(mat4(1.0f), 1.0f);
  return b.load();
}

RenderConfig small_config(int depth) {
  RenderConfig cfg;
  cfg.width = cfg.height = kSize;
  cfg.spp = {2, 2};
  cfg.max_depth = depth;
  cfg.threads = 2;
  return cfg;
}

RgbImage render(double emission, int depth) {
  const Scene scene = emitter_before_wall(emission);
  ArenaPool pool;
  return render_scene(pool, scene, small_config(depth)).film.image();
}

/// Red of the pixel at (x, y).
float red(const RgbImage& img, int x, int y) { return img.rgb[(size_t(y) * size_t(img.width) + size_t(x)) * 3]; }

// The view spans x in ±0.55 at z = −1: column 2 (x ≈ −0.38) sees the emitter,
// column 13 (x ≈ +0.38, past its edge at 0) the wall alone.
constexpr int kEmitterColumn = 2, kWallColumn = 13;

TEST(DenormalsInTiles, ADenormalEmissionIsReadAsZero) {
  const double e = std::ldexp(1.0, -130);
  const RgbImage flushed = render(e, 0);
  const RgbImage scaled = render(std::ldexp(e, 64), 0);
  for (int y = 0; y < kSize; ++y) {
    EXPECT_EQ(red(flushed, kEmitterColumn, y), 0.0f) << "row " << y;
    EXPECT_EQ(double(red(scaled, kEmitterColumn, y)), std::ldexp(e, 64)) << "row " << y;
  }
}

TEST(DenormalsInTiles, ADenormalResultIsFlushedToZero) {
  const double e = std::ldexp(1.0, -120);
  const RgbImage flushed = render(e, 1);
  const RgbImage scaled = render(std::ldexp(e, 64), 1);
  int lit = 0;
  for (int y = 0; y < kSize; ++y) {
    // The emitter seen directly is a normal number and stays.
    EXPECT_EQ(double(red(flushed, kEmitterColumn, y)), e) << "row " << y;
    // The wall's light is below FLT_MIN: flushed, though it is there.
    const double unflushed = std::ldexp(double(red(scaled, kWallColumn, y)), -64);
    EXPECT_LT(unflushed, double(std::numeric_limits<float>::min())) << "row " << y;
    lit += unflushed > 0.0;
    EXPECT_EQ(red(flushed, kWallColumn, y), 0.0f) << "row " << y << ", unflushed " << unflushed;
  }
  EXPECT_GT(lit, kSize / 2) << "the wall is lit by the emitter";
}

TEST(DenormalsInTiles, TheCallersModeIsRestored) {
  const Scene scene = emitter_before_wall(std::ldexp(1.0, -130));
  const RenderConfig cfg = small_config(1);
  const PreparedScene prepared(scene, cfg.tlas, cfg.accel);
  const PathIntegrator integrator(scene, prepared.accel, prepared.lights, cfg);
  const unsigned original = _mm_getcsr();
  // The default mode, and one with DAZ alone, each come back bit for bit.
  for (unsigned mode : {original & ~(kFtz | kDaz), (original & ~kFtz) | kDaz}) {
    _mm_setcsr(mode);
    Film film(kSize, kSize);
    TraceCounters counters;
    integrator.render_tile(Tile{0, 0, kSize, kSize}, film, counters);
    const unsigned after = _mm_getcsr();
    _mm_setcsr(original);
    EXPECT_EQ(after, mode) << std::hex << "MXCSR before 0x" << mode << ", after 0x" << after;
    // The tile ran here, under the flush: the denormal emitter came out 0.
    EXPECT_EQ(film.at(kEmitterColumn, kSize / 2).sum[0], 0.0);
    EXPECT_GT(counters.camera_rays, 0u);
  }
}

}  // namespace
}  // namespace tessera
