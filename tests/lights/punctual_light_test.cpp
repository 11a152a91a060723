// KHR_lights_punctual against closed forms: a point light over a Lambertian
// plane gives L = ρ/π · I cos θ / d² (inverse square, cosine), a spot light
// adds the extension's cone falloff, a directional light gives ρ/π · E cos θ;
// and light selection between area and punctual lights stays unbiased.
#include "scheduler/render_scene.h"
#include "support/small_render.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

namespace tessera {
namespace {

using nlohmann::json;

constexpr float kAlbedo = 0.5f;
constexpr float kHalf = 2.0f;  // the plane is [-2, 2]² at z = 0
constexpr int kSize = 32;

/// A Lambertian plane facing +z, seen from above by an orthographic camera it fills.
test::GltfBuilder plane_scene() {
  test::GltfBuilder b;
  const int m = b.material(vec3(kAlbedo));
  b.node(b.mesh({{-kHalf, -kHalf, 0}, {kHalf, -kHalf, 0}, {kHalf, kHalf, 0}, {-kHalf, kHalf, 0}}, {0, 1, 2, 0, 2, 3}, m));
  b.orthographic_camera(glm::translate(mat4(1.0f), vec3(0, 0, 5)), kHalf, kHalf);
  return b;
}

/// The plane point seen through film position (x + sx, y + sy) of pixel (x, y).
vec3 pixel_point(int x, int y, float sx = 0.5f, float sy = 0.5f) {
  const float fx = (float(x) + sx) / kSize, fy = (float(y) + sy) / kSize;
  return vec3((2.0f * fx - 1.0f) * kHalf, (1.0f - 2.0f * fy) * kHalf, 0.0f);
}

/// A closed form averaged over the pixel (as the render's stratified samples
/// average it), so steep falloffs are compared fairly.
template <typename Fn>
double pixel_average(int x, int y, Fn&& fn) {
  constexpr int n = 16;
  double sum = 0.0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) sum += fn(pixel_point(x, y, (i + 0.5f) / n, (j + 0.5f) / n));
  return sum / (n * n);
}

RenderResult render(const Scene& scene, int depth = 1, int spp = 4) {
  return test::render_square(scene, kSize, depth, spp);
}

json point_light(float intensity, vec3 color = vec3(1.0f)) {
  return {{"type", "point"}, {"intensity", intensity}, {"color", {color.x, color.y, color.z}}};
}

TEST(PointLight, IrradianceOnADiffusePlaneIsInverseSquareTimesCosine) {
  const float h = 1.0f, intensity = 10.0f;
  test::GltfBuilder b = plane_scene();
  b.light(point_light(intensity, vec3(1.0f, 0.5f, 0.25f)), glm::translate(mat4(1.0f), vec3(0, 0, h)));
  const Scene scene = b.load();
  ASSERT_EQ(scene.punctual_lights.size(), 1u);
  const RenderResult r = render(scene);
  EXPECT_EQ(r.stats.punctual_lights, 1u);
  EXPECT_NE(r.stats.variant.find("punctual"), std::string::npos);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const double expected = pixel_average(x, y, [&](vec3 p) {
        const float d2 = h * h + p.x * p.x + p.y * p.y;
        return kAlbedo / kPi * intensity * (h / std::sqrt(d2)) / d2;  // ρ/π · I cos θ / d²
      });
      ASSERT_NEAR(r.film.at(x, y).mean(0), expected, 0.005 * expected) << x << "," << y;
      ASSERT_NEAR(r.film.at(x, y).mean(1), 0.5 * expected, 0.005 * expected) << x << "," << y;
      ASSERT_NEAR(r.film.at(x, y).mean(2), 0.25 * expected, 0.005 * expected) << x << "," << y;
    }
}

TEST(PointLight, RangeWindowsTheFalloffToZero) {
  const float h = 1.0f, intensity = 10.0f, range = 1.5f;
  test::GltfBuilder b = plane_scene();
  json l = point_light(intensity);
  l["range"] = range;
  b.light(l, glm::translate(mat4(1.0f), vec3(0, 0, h)));
  const RenderResult r = render(b.load());
  for (int y = 0; y < kSize; y += 2)
    for (int x = 0; x < kSize; x += 2) {
      const vec3 p = pixel_point(x, y);
      const float d2 = h * h + p.x * p.x + p.y * p.y;
      const float d = std::sqrt(d2);
      const float window = std::clamp(1.0f - std::pow(d / range, 4.0f), 0.0f, 1.0f);
      const float expected = kAlbedo / kPi * intensity * (h / d) / d2 * window;
      if (d > range + 0.1f) {
        ASSERT_EQ(r.film.at(x, y).mean(0), 0.0) << x << "," << y;
      } else if (d < range - 0.1f) {
        ASSERT_NEAR(r.film.at(x, y).mean(0), expected, 0.01 * expected + 1e-4) << x << "," << y;
      }
    }
}

TEST(SpotLight, ConeFalloffFollowsTheExtension) {
  const float h = 1.0f, intensity = 10.0f, inner = 0.3f, outer = 0.6f;
  test::GltfBuilder b = plane_scene();
  b.light({{"type", "spot"}, {"intensity", intensity}, {"spot", {{"innerConeAngle", inner}, {"outerConeAngle", outer}}}},
          glm::translate(mat4(1.0f), vec3(0, 0, h)));  // points down its node's −z
  const RenderResult r = render(b.load(), 1, 16);
  const float scale = 1.0f / (std::cos(inner) - std::cos(outer));
  int inside = 0, falloff = 0, outside = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const vec3 p = pixel_point(x, y);
      const float d2 = h * h + p.x * p.x + p.y * p.y;
      const float cos = h / std::sqrt(d2);
      const float angle = std::acos(cos);
      const double expected = pixel_average(x, y, [&](vec3 q) {
        const float e2 = h * h + q.x * q.x + q.y * q.y;
        const float c = h / std::sqrt(e2);
        const float a = std::clamp((c - std::cos(outer)) * scale, 0.0f, 1.0f);  // the extension's falloff, squared
        return kAlbedo / kPi * intensity * c / e2 * a * a;
      });
      const double got = r.film.at(x, y).mean(0);
      // Every pixel matches the closed form; where none of it is in the cone it is black.
      if (expected == 0.0) {
        ASSERT_EQ(got, 0.0) << x << "," << y;
        ++outside;
      } else {
        // 1% of the value, or 0.06% of the peak (1.6) where the cone edge cuts the pixel.
        ASSERT_NEAR(got, expected, 0.01 * expected + 1e-3) << x << "," << y;
        if (angle < inner - 0.05f) {
          ASSERT_NEAR(got, expected, 0.005 * expected) << x << "," << y;  // full intensity
          ++inside;
        } else {
          ++falloff;
        }
      }
    }
  EXPECT_GT(inside, 8);
  EXPECT_GT(falloff, 20);
  EXPECT_GT(outside, 100);
}

TEST(DirectionalLight, UniformIrradianceTimesCosine) {
  const float lux = 3.0f, tilt = 1.0f;  // radians from the vertical
  test::GltfBuilder b = plane_scene();
  const mat4 rot = glm::rotate(mat4(1.0f), tilt, vec3(1, 0, 0));
  b.light({{"type", "directional"}, {"intensity", lux}}, glm::translate(mat4(1.0f), vec3(0, 0, 3)) * rot);
  const Scene scene = b.load();
  ASSERT_EQ(scene.punctual_lights.size(), 1u);
  const float cos = -scene.punctual_lights[0].direction.z;
  EXPECT_NEAR(cos, std::cos(tilt), 1e-5f);
  const RenderResult r = render(scene, 1, 1);
  const float expected = kAlbedo / kPi * lux * cos;
  for (const FilmPixel& p : r.film.pixels()) ASSERT_NEAR(p.mean(0), expected, 1e-4 * expected);
}

TEST(DirectionalLight, OccludersCastShadows) {
  test::GltfBuilder b = plane_scene();
  // A black square at height 1; light travelling towards +y at 45° casts its
  // shadow one unit along +y, onto plane the camera sees past the square.
  const int m = b.material(vec3(0.0f));
  b.node(b.mesh({{-0.5f, -0.5f, 1}, {0.5f, -0.5f, 1}, {0.5f, 0.5f, 1}, {-0.5f, 0.5f, 1}}, {0, 1, 2, 0, 2, 3}, m));
  b.light({{"type", "directional"}, {"intensity", 2.0}}, glm::rotate(mat4(1.0f), kPi / 4, vec3(1, 0, 0)));
  const RenderResult r = render(b.load(), 1, 1);
  const double lit = kAlbedo / kPi * 2.0 * std::cos(kPi / 4);
  EXPECT_EQ(r.film.at(16, 8).mean(0), 0.0);        // (0, 1): in the shadow
  EXPECT_NEAR(r.film.at(4, 8).mean(0), lit, 1e-4);  // (-1.5, 1): beside it
  EXPECT_NEAR(r.film.at(16, 28).mean(0), lit, 1e-4);  // (0, -1.5): before it
  EXPECT_EQ(r.film.at(16, 16).mean(0), 0.0);        // the black square itself
}

TEST(LightSelection, AreaAndPunctualTogetherSumTheirContributions) {
  // An emissive quad and a point light above a plane, with indirect light:
  // rendering both at once must equal the two separate renders added.
  auto scene_with = [](bool area, bool point) {
    test::GltfBuilder b = plane_scene();
    // The quad is there in every variant (it shadows and absorbs); it only emits in some.
    const int e = b.material(vec3(0.0f), vec3(area ? 4.0f : 0.0f), "light");
    // Faces down (−z): wound clockwise seen from above.
    b.node(b.mesh({{-0.3f, -0.3f, 1.5f}, {-0.3f, 0.3f, 1.5f}, {0.3f, 0.3f, 1.5f}, {0.3f, -0.3f, 1.5f}}, {0, 1, 2, 0, 2, 3}, e));
    if (point) b.light(point_light(3.0f), glm::translate(mat4(1.0f), vec3(1.0f, 0.5f, 0.7f)));
    // A wall to give light a second bounce.
    const int w = b.material(vec3(0.8f));
    b.node(b.mesh({{-2, 2, 0}, {2, 2, 0}, {2, 2, 2}, {-2, 2, 2}}, {0, 2, 1, 0, 3, 2}, w));
    return b.load();
  };
  const test::FilmMean both = test::film_mean(render(scene_with(true, true), 3, 8).film);
  const test::FilmMean area = test::film_mean(render(scene_with(true, false), 3, 8).film);
  const test::FilmMean point = test::film_mean(render(scene_with(false, true), 3, 8).film);
  for (int c = 0; c < 3; ++c) {
    const double sum = area.mean[c] + point.mean[c];
    const double se = std::sqrt(both.stderr_[c] * both.stderr_[c] + area.stderr_[c] * area.stderr_[c] +
                                point.stderr_[c] * point.stderr_[c]);
    EXPECT_GT(area.mean[c], 0.0);
    EXPECT_GT(point.mean[c], 0.0);
    EXPECT_NEAR(both.mean[c], sum, 4.0 * se + 1e-6) << "channel " << c;
  }
}

TEST(PunctualLights, NeverSeenByCameraRays) {
  test::GltfBuilder b;
  const int m = b.material(vec3(0.0f));  // a black floor: only the light itself could show
  b.node(b.mesh({{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}}, {0, 1, 2}, m));
  b.orthographic_camera(glm::translate(mat4(1.0f), vec3(0, 0, 5)), 1, 1);
  b.light(point_light(1000.0f), mat4(1.0f));  // in plain view
  const RenderResult r = render(b.load(), 3, 1);
  for (const FilmPixel& p : r.film.pixels()) ASSERT_EQ(p.mean(0), 0.0);
}

}  // namespace
}  // namespace tessera
