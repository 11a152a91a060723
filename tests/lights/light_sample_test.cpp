// sample_light (lights/light_sample.h): an area-light sample's solid-angle
// pdf is the one MIS weighs an emitter hit with (LightSampler::pdf_area ·
// d² / cos), a punctual light's sample is a delta with its selection
// probability that ends at the light (or at infinity), emitters facing away
// give no sample, and the emitter hook can drop a sample or set its radiance.
#include "lights/light_sample.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

namespace tessera {
namespace {

using nlohmann::json;

/// Two emissive squares at z = 1 facing down (−z), of different power.
test::GltfBuilder two_lights() {
  test::GltfBuilder b;
  const int dim = b.material(vec3(0.0f), vec3(1.0f, 2.0f, 3.0f));
  const int bright = b.material(vec3(0.0f), vec3(5.0f));
  const std::vector<uint32_t> down = {0, 2, 1, 0, 3, 2};
  b.node(b.mesh({{-1, -1, 1}, {0, -1, 1}, {0, 0, 1}, {-1, 0, 1}}, down, dim));
  b.node(b.mesh({{0.5f, 0, 1}, {1, 0, 1}, {1, 0.5f, 1}, {0.5f, 0.5f, 1}}, down, bright));
  return b;
}

/// Records the emissive triangle each area-light sample lies on.
struct Recorder {
  AreaSample* last;
  bool operator()(const AreaSample& a, vec3&) const {
    *last = a;
    return true;
  }
};

TEST(LightSample, AreaPdfIsTheEmitterHitPdf) {
  const Scene scene = two_lights().load();
  const AreaLights area(scene);
  const LightSampler lights(area, {}, 1.0f);
  const vec3 p(0.1f, 0.2f, 0.0f);
  int sampled = 0;
  for (int k = 0; k < 64; ++k) {
    const float u_choose = (float(k) + 0.5f) / 64.0f;
    const vec2 u((float(k % 8) + 0.5f) / 8.0f, (float(k / 8) + 0.5f) / 8.0f);
    AreaSample a;
    LightSample ls;
    ASSERT_TRUE((sample_light<true, false>(lights, u_choose, u, p, ls, Recorder{&a})));
    ++sampled;
    EXPECT_FALSE(ls.is_delta);
    EXPECT_FALSE(ls.infinite());
    EXPECT_NEAR(glm::length(ls.wi), 1.0f, 1e-6f);
    EXPECT_LT(glm::length(p + ls.dist * ls.wi - ls.p), 1e-5f);
    EXPECT_EQ(ls.li, scene.materials[scene.meshes[scene.instances[a.instance].mesh].triangle_material[a.prim]].emission);
    // What an emitter hit at ls.p weighs BSDF sampling against.
    const float cos_l = std::abs(glm::dot(ls.n, ls.wi));
    const float hit_pdf = lights.pdf_area(a.instance, a.prim) * ls.dist * ls.dist / cos_l;
    EXPECT_NEAR(ls.pdf, hit_pdf, 1e-5f * hit_pdf);
  }
  EXPECT_EQ(sampled, 64);
}

TEST(LightSample, EmittersFacingAwayGiveNoSample) {
  const Scene scene = two_lights().load();
  const AreaLights area(scene);
  const LightSampler lights(area, {}, 1.0f);
  LightSample ls;
  for (int k = 0; k < 16; ++k)
    EXPECT_FALSE((sample_light<true, false>(lights, (float(k) + 0.5f) / 16.0f, vec2(0.3f, 0.6f), vec3(0, 0, 2), ls)));
}

TEST(LightSample, TheEmitterHookDropsOrSetsRadiance) {
  const Scene scene = two_lights().load();
  const AreaLights area(scene);
  const LightSampler lights(area, {}, 1.0f);
  LightSample ls;
  const auto drop = [](const AreaSample&, vec3&) { return false; };
  EXPECT_FALSE((sample_light<true, false>(lights, 0.5f, vec2(0.5f), vec3(0.0f), ls, drop)));
  const auto green = [](const AreaSample&, vec3& li) {
    li = vec3(0, 1, 0);
    return true;
  };
  ASSERT_TRUE((sample_light<true, false>(lights, 0.5f, vec2(0.5f), vec3(0.0f), ls, green)));
  EXPECT_EQ(ls.li, vec3(0, 1, 0));
}

TEST(LightSample, PunctualLightsAreDeltasWithTheirSelectionProbability) {
  test::GltfBuilder b = two_lights();
  const vec3 at(0.2f, -0.3f, 0.8f);
  b.light({{"type", "point"}, {"intensity", 4.0}}, glm::translate(mat4(1.0f), at));
  b.light({{"type", "directional"}, {"intensity", 2.0}});  // travels along −z
  const Scene scene = b.load();
  ASSERT_EQ(scene.punctual_lights.size(), 2u);
  const AreaLights area(scene);
  const LightSampler lights(area, scene.punctual_lights, 1.0f);
  const vec3 p(0.0f);
  int point = 0, directional = 0, area_samples = 0;
  for (int k = 0; k < 256; ++k) {
    const float u_choose = (float(k) + 0.5f) / 256.0f;
    const LightChoice ch = lights.choose(u_choose);
    AreaSample a;
    LightSample ls;
    if (!sample_light<true, true>(lights, u_choose, vec2(0.25f, 0.75f), p, ls, Recorder{&a})) continue;
    if (ch.area) {
      ++area_samples;
      EXPECT_FALSE(ls.is_delta);
      const float cos_l = std::abs(glm::dot(ls.n, ls.wi));
      const float hit_pdf = lights.pdf_area(a.instance, a.prim) * ls.dist * ls.dist / cos_l;
      EXPECT_NEAR(ls.pdf, hit_pdf, 1e-5f * hit_pdf);
      continue;
    }
    EXPECT_TRUE(ls.is_delta);
    EXPECT_EQ(ls.pdf, ch.prob);
    if (scene.punctual_lights[ch.punctual].type == PunctualLight::Type::Point) {
      ++point;
      EXPECT_FALSE(ls.infinite());
      EXPECT_EQ(ls.p, at);
      EXPECT_NEAR(ls.dist, glm::length(at), 1e-6f);
      EXPECT_NEAR(glm::length(ls.li), glm::length(vec3(4.0f)) / glm::dot(at, at), 1e-4f);
    } else {
      ++directional;
      EXPECT_TRUE(ls.infinite());
      EXPECT_EQ(ls.wi, vec3(0, 0, 1));
      EXPECT_EQ(ls.li, vec3(2.0f));
    }
  }
  EXPECT_GT(point, 0);
  EXPECT_GT(directional, 0);
  EXPECT_GT(area_samples, 0);
}

}  // namespace
}  // namespace tessera
