// Renders under an environment light: the furnace (a lone convex Lambertian
// object of albedo ρ under a uniform radiance L shows exactly ρ·L wherever it
// covers a pixel, and L around it), alpha (coverage, or 1 where a visible
// environment is seen), the AOVs and their EXR channels, the variant and
// feature lines, and the warnings for a black image.
#include "io/exr_io.h"
#include "render/render_config.h"
#include "scheduler/render_outputs.h"
#include "scheduler/render_scene.h"
#include "shading/bsdf.h"
#include "shading/bsdf_albedo.h"
#include "support/test_scenes.h"

#include <glm/gtc/matrix_transform.hpp>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

namespace tessera {
namespace {

using nlohmann::json;

constexpr float kAlbedo = 0.6f;
constexpr float kRadiance = 0.75f;

/// A unit box [-1, 1]^3 of albedo kAlbedo, seen through no camera of its own.
Scene lone_box(vec3 emission = vec3(0.0f)) {
  test::GltfBuilder b;
  const int m = b.material(vec3(kAlbedo), emission);
  b.node(test::box_mesh(b, vec3(-1.0f), vec3(1.0f), m));
  return b.load();
}

RenderConfig config(const char* extra = "{}") {
  RenderConfig c = RenderConfig::from_json(json::parse(R"({"width": 33, "height": 33, "spp": [2, 2], "max_depth": 4,
      "threads": 2, "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]}})"));
  return RenderConfig::from_json(json::parse(extra), c);
}

RenderResult render(const Scene& s, const RenderConfig& cfg) {
  ArenaPool pool;
  return render_scene(pool, s, cfg);
}

bool contains(const std::vector<std::string>& ws, const std::string& needle) {
  for (const std::string& w : ws)
    if (w.find(needle) != std::string::npos) return true;
  return false;
}

TEST(EnvironmentFurnace, LambertianBoxShowsAlbedoTimesRadianceAndTheSkyAroundIt) {
  const Scene box = lone_box();
  for (const int depth : {1, 4}) {
    for (const bool visible : {true, false}) {
      RenderConfig cfg = config(visible ? R"({"environment": [0.75, 0.75, 0.75]})"
                                        : R"({"environment": {"radiance": [0.75, 0.75, 0.75], "visible": false}})");
      cfg.max_depth = depth;
      const RenderResult r = render(box, cfg);
      EXPECT_EQ(r.stats.variant, "lambert+env");
      size_t covered = 0, open = 0;
      for (const FilmPixel& p : r.film.pixels()) {
        ASSERT_EQ(p.n, 4u);
        // With the environment hidden, alpha is the box's coverage; seen, it is 1 everywhere.
        if (visible) {
          EXPECT_EQ(p.opaque, p.n);
          continue;
        }
        const bool all_box = p.opaque == p.n, all_sky = p.opaque == 0;
        for (int c = 0; c < 3; ++c) {
          if (all_sky) {
            EXPECT_EQ(p.mean(c), 0.0);
          }
          if (all_box) {
            EXPECT_NEAR(p.mean(c), kAlbedo * kRadiance, 2e-6);
          }
        }
        covered += all_box;
        open += all_sky;
      }
      if (!visible) {
        EXPECT_GT(covered, 100u);
        EXPECT_GT(open, 100u);
      }
    }
  }
}

TEST(EnvironmentFurnace, EveryPixelOfAVisibleSkyIsExactlyItsRadianceOrTheBoxs) {
  const RenderResult r = render(lone_box(), config(R"({"environment": [0.75, 0.75, 0.75]})"));
  // A pixel is a mixture of box (ρL) and sky (L) samples: its mean is one of
  // the five mixtures of 4 samples, each exactly.
  for (const FilmPixel& p : r.film.pixels()) {
    const double m = p.mean(1);
    const double k = (double(kRadiance) - m) / (double(kRadiance) * (1.0 - double(kAlbedo)));  // fraction on the box
    EXPECT_NEAR(k * 4.0, std::round(k * 4.0), 2e-5) << m;
  }
}

/// A 10 × 10 quad in z = 0 facing +Z of `material`, seen by an orthographic
/// camera whose rays all meet it at `view_deg` from its normal.
Scene lit_quad(const json& material, float view_deg) {
  test::GltfBuilder b;
  const int m = b.material_json(material);
  b.node(b.mesh({vec3(-5, -5, 0), vec3(5, -5, 0), vec3(5, 5, 0), vec3(-5, 5, 0)}, {0, 1, 2, 0, 2, 3}, m));
  const float a = glm::radians(view_deg);
  const mat4 to_world = glm::translate(mat4(1.0f), 3.0f * vec3(0.0f, std::sin(a), std::cos(a))) *
                        glm::rotate(mat4(1.0f), -a, vec3(1.0f, 0.0f, 0.0f));
  b.orthographic_camera(to_world, 0.5f, 0.5f);
  return b.load();
}

json principled(float metallic, float roughness) {
  return {{"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 1}}, {"metallicFactor", metallic}, {"roughnessFactor", roughness}}}};
}

struct QuadMean {
  double mean, standard_error;
};
QuadMean quad_mean(const RenderResult& r) {
  double sum = 0.0, var = 0.0;
  for (const FilmPixel& p : r.film.pixels()) {
    sum += p.mean(1);
    var += p.variance_of_mean(1);
  }
  const double n = double(r.film.pixels().size());
  return {sum / n, std::sqrt(var) / n};
}

// A white metal under a uniform sky reflects its single-scattering directional
// albedo E(μ) (the table the BSDF's diffuse weight uses); a white dielectric
// reflects E(μ) by its specular lobe and the rest, 1 − E(μ), by its diffuse
// one: all of it.
TEST(EnvironmentFurnace, GgxMetalShowsItsDirectionalAlbedoAndAWhiteDielectricAllOfTheLight) {
  for (const float view : {0.0f, 60.0f}) {
    for (const float roughness : {0.3f, 0.7f}) {
      const float mu = std::cos(glm::radians(view)), alpha = roughness * roughness;
      const RenderConfig cfg = config(R"({"camera": "auto", "environment": [0.75, 0.75, 0.75], "width": 16,
                                          "height": 16, "spp": [24, 24], "max_depth": 1})");
      const QuadMean metal = quad_mean(render(lit_quad(principled(1.0f, roughness), view), cfg));
      const double e = SpecularAlbedo::get().E(mu, alpha, 1.0f);
      std::printf("roughness %.1f, view %2.0f deg: metal %.5f (SE %.5f), table E %.5f\n", roughness, view,
                  metal.mean / kRadiance, metal.standard_error / kRadiance, e);
      EXPECT_LT(metal.standard_error, 0.0015 * metal.mean);
      EXPECT_NEAR(metal.mean, kRadiance * e, 0.005 * kRadiance * e) << "roughness " << roughness << ", view " << view;
      const QuadMean white = quad_mean(render(lit_quad(principled(0.0f, roughness), view), cfg));
      EXPECT_LT(white.standard_error, 0.0015 * white.mean);
      EXPECT_NEAR(white.mean, kRadiance, 0.005 * kRadiance) << "roughness " << roughness << ", view " << view;
    }
  }
}

// Clearcoat over a white dielectric: the coat returns c·Fc(μ)·E(μ, α_c) (its
// GGX lobe has no Fresnel of its own) and passes 1 − c·Fc(μ), which the
// base returns whole. Sheen over a black metal returns its tabulated albedo
// E_sheen(μ) and passes the rest to the metal, which reflects only what
// Schlick's F90 = 1 gives it at grazing, E(μ, α, F0 = 0).
TEST(EnvironmentFurnace, ClearcoatAndSheenShowTheirAlbedos) {
  const RenderConfig cfg = config(R"({"camera": "auto", "environment": [0.75, 0.75, 0.75], "width": 16,
                                      "height": 16, "spp": [24, 24], "max_depth": 1})");
  for (const float view : {0.0f, 60.0f}) {
    const float mu = std::cos(glm::radians(view));
    json coated = principled(0.0f, 0.5f);
    coated["extensions"] = {{"KHR_materials_clearcoat", {{"clearcoatFactor", 1.0}, {"clearcoatRoughnessFactor", 0.3}}}};
    const RenderResult rc = render(lit_quad(coated, view), cfg);
    EXPECT_EQ(rc.stats.variant, "full");
    const QuadMean c = quad_mean(rc);
    const double fc = ggx::schlick(LayerLobes::kCoatF0, mu);
    const double expected = fc * SpecularAlbedo::get().E(mu, 0.09f, 1.0f) + (1.0 - fc);
    std::printf("clearcoat, view %2.0f deg: %.5f (SE %.5f), expected %.5f\n", view, c.mean / kRadiance,
                c.standard_error / kRadiance, expected);
    EXPECT_LT(c.standard_error, 0.001 * c.mean);
    EXPECT_NEAR(c.mean, kRadiance * expected, 0.005 * kRadiance * expected) << "view " << view;

    json sheen = {{"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 0, 1}}, {"metallicFactor", 1.0}, {"roughnessFactor", 0.5}}},
                  {"extensions", {{"KHR_materials_sheen", {{"sheenColorFactor", {1, 1, 1}}, {"sheenRoughnessFactor", 0.5}}}}}};
    const QuadMean sh = quad_mean(render(lit_quad(sheen, view), cfg));
    const double es = SheenAlbedo::get().E(mu, 0.5f);
    const double es_total = es + (1.0 - es) * SpecularAlbedo::get().E(mu, 0.25f, 0.0f);
    std::printf("sheen, view %2.0f deg: %.5f (SE %.5f), tables %.5f\n", view, sh.mean / kRadiance,
                sh.standard_error / kRadiance, es_total);
    EXPECT_LT(sh.standard_error, 0.004 * sh.mean);
    EXPECT_NEAR(sh.mean, kRadiance * es_total, 0.01 * kRadiance * es_total) << "view " << view;
  }
}

TEST(EnvironmentAuto, ASceneWithoutLightsIsLitAndWarnedOf) {
  const RenderResult r = render(lone_box(), config());
  EXPECT_TRUE(contains(r.stats.warnings, "no light")) << r.stats.warnings.size();
  EXPECT_TRUE(contains(r.stats.features_used, "environment light"));
  EXPECT_NEAR(r.film.at(16, 16).mean(0), kAlbedo * kAutoEnvironmentRadiance, 2e-6);
  EXPECT_NEAR(r.film.at(0, 0).mean(0), kAutoEnvironmentRadiance, 1e-6);
}

TEST(EnvironmentAuto, ASceneWithLightsGetsNoEnvironment) {
  const RenderResult r = render(lone_box(vec3(1.0f)), config());
  EXPECT_FALSE(contains(r.stats.warnings, "no light"));
  EXPECT_TRUE(contains(r.stats.features_left_out, "environment light"));
  EXPECT_EQ(r.stats.variant, "lambert");
  EXPECT_EQ(r.film.at(0, 0).mean(0), 0.0);
  EXPECT_EQ(r.film.at(0, 0).opaque, 0u);  // the sky is nothing: alpha 0
}

TEST(BlackImage, NothingEmitsIsWarnedOf) {
  const RenderResult r = render(lone_box(), config(R"({"environment": "none"})"));
  EXPECT_EQ(r.film.mean_rgb(), dvec3(0.0));
  EXPECT_TRUE(contains(r.stats.warnings, "nothing in the scene emits")) << (r.stats.warnings.empty() ? "" : r.stats.warnings.back());
}

TEST(BlackImage, NothingInViewIsWarnedOf) {
  // An emissive box behind the camera: lights exist, so no environment; no ray finds the box.
  const RenderResult r = render(lone_box(vec3(1.0f)), config(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 8]}})"));
  EXPECT_EQ(r.film.mean_rgb(), dvec3(0.0));
  EXPECT_TRUE(contains(r.stats.warnings, "no camera ray hit the scene"));
}

TEST(BlackImage, ALitImageIsNotWarnedOf) {
  const RenderResult r = render(lone_box(vec3(1.0f)), config());
  EXPECT_GT(r.film.mean_rgb().x, 0.0);
  EXPECT_FALSE(contains(r.stats.warnings, "the image is black"));
}

TEST(Aovs, FirstHitValuesOfTheBoxsFrontFace) {
  const RenderResult r = render(lone_box(), config(R"({"aovs": ["albedo", "normal", "depth", "position"]})"));
  const std::vector<ChannelPlane> ch = r.film.extra_channels();
  std::vector<std::string> names;
  for (const ChannelPlane& p : ch) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"A", "albedo.R", "albedo.G", "albedo.B", "N.X", "N.Y", "N.Z", "Z", "P.X",
                                             "P.Y", "P.Z"}));
  auto at = [&](const char* name, int x, int y) {
    for (const ChannelPlane& p : ch)
      if (p.name == name) return p.values[size_t(y) * 33 + size_t(x)];
    ADD_FAILURE() << name;
    return -1.0f;
  };
  // The centre pixel sees the face z = 1 at distance 4 (rays within 0.7° of the axis).
  EXPECT_EQ(at("A", 16, 16), 1.0f);
  EXPECT_NEAR(at("albedo.G", 16, 16), kAlbedo, 1e-6f);
  EXPECT_NEAR(at("N.Z", 16, 16), 1.0f, 1e-6f);
  EXPECT_NEAR(at("N.X", 16, 16), 0.0f, 1e-6f);
  EXPECT_NEAR(at("Z", 16, 16), 4.0f, 4.0f * 1e-4f);
  EXPECT_NEAR(at("P.Z", 16, 16), 1.0f, 1e-5f);
  EXPECT_NEAR(at("P.X", 16, 16), 0.0f, 0.05f);  // half a pixel: 0.044
  // A corner pixel sees only the sky: alpha 1 (visible), AOVs 0.
  EXPECT_EQ(at("A", 0, 0), 1.0f);
  EXPECT_EQ(at("Z", 0, 0), 0.0f);
  EXPECT_EQ(at("albedo.R", 0, 0), 0.0f);
}

TEST(Aovs, OffByDefaultAndOnlyAlphaIsExtra) {
  const RenderResult r = render(lone_box(), config());
  const std::vector<ChannelPlane> ch = r.film.extra_channels();
  ASSERT_EQ(ch.size(), 1u);
  EXPECT_EQ(ch[0].name, "A");
}

TEST(Aovs, WrittenAsExrChannels) {
  const RenderConfig cfg = config(R"({"aovs": ["normal", "depth"]})");
  const RenderResult r = render(lone_box(), cfg);
  const std::string path = (std::filesystem::temp_directory_path() / ("tessera-aov-" + std::to_string(getpid()) + ".exr")).string();
  RenderOutputs out;
  out.image = path;
  write_render_outputs(out, r.film, r.stats, cfg);
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<std::string> names(spec.channelnames.begin(), spec.channelnames.end());
  in->close();
  std::filesystem::remove(path);
  for (const char* n : {"R", "G", "B", "A", "N.X", "N.Y", "N.Z", "Z"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  EXPECT_EQ(names.size(), 8u);
}

}  // namespace
}  // namespace tessera
