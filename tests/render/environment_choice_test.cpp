// The environment choice (config key `environment`): its JSON forms and the
// errors naming the member at fault, the spec written back, and what each
// form gives a scene with and without lights of its own. The AOV list (config
// key `aovs`) beside it: both are lists of names checked the same way.
#include "render/environment_choice.h"
#include "render/render_config.h"

#include <gtest/gtest.h>

namespace tessera {
namespace {

using nlohmann::json;

EnvironmentSpec parse(const char* text) { return parse_environment_spec(json::parse(text), "config.environment"); }

std::string error_field(const char* text) {
  try {
    (void)parse(text);
  } catch (const InputError& e) {
    return e.field();
  }
  return "(no error)";
}

TEST(EnvironmentSpec, EachFormParses) {
  EXPECT_EQ(parse(R"("auto")").kind, EnvironmentSpec::Kind::Auto);
  EXPECT_EQ(parse(R"("none")").kind, EnvironmentSpec::Kind::None);
  const EnvironmentSpec u = parse("[0.5, 1, 2]");
  EXPECT_EQ(u.kind, EnvironmentSpec::Kind::Uniform);
  EXPECT_EQ(u.radiance, vec3(0.5f, 1.0f, 2.0f));
  EXPECT_TRUE(u.visible);
  const EnvironmentSpec hidden = parse(R"({"radiance": [1, 1, 1], "visible": false})");
  EXPECT_EQ(hidden.kind, EnvironmentSpec::Kind::Uniform);
  EXPECT_FALSE(hidden.visible);
  const EnvironmentSpec m = parse(R"({"image": "sky.exr", "strength": 2.5, "rotation_deg": -90})");
  EXPECT_EQ(m.kind, EnvironmentSpec::Kind::Image);
  EXPECT_EQ(m.image, "sky.exr");
  EXPECT_FLOAT_EQ(m.strength, 2.5f);
  EXPECT_FLOAT_EQ(m.rotation_deg, -90.0f);
  EXPECT_TRUE(m.visible);
}

TEST(EnvironmentSpec, WrittenBackParsesToTheSameSpec) {
  for (const char* text : {R"("auto")", R"("none")", "[0.5, 1, 2]", R"({"radiance": [1, 2, 3], "visible": false})",
                           R"({"image": "maps/sky.hdr", "strength": 3, "rotation_deg": 45, "visible": false})"}) {
    const EnvironmentSpec s = parse(text);
    EXPECT_EQ(parse_environment_spec(environment_spec_to_json(s), "config.environment"), s) << text;
  }
}

TEST(EnvironmentSpec, ErrorsNameTheMemberAtFault) {
  EXPECT_EQ(error_field(R"("sunny")"), "config.environment");
  EXPECT_EQ(error_field("[1, 2]"), "config.environment");
  EXPECT_EQ(error_field("[1, -1, 0]"), "config.environment[1]");
  EXPECT_EQ(error_field("[1, 1e30, 0]"), "config.environment[1]");
  EXPECT_EQ(error_field(R"([1, "x", 0])"), "config.environment[1]");
  EXPECT_EQ(error_field("7"), "config.environment");
  EXPECT_EQ(error_field(R"({"visible": true})"), "config.environment");
  EXPECT_EQ(error_field(R"({"image": 3})"), "config.environment.image");
  EXPECT_EQ(error_field(R"({"image": ""})"), "config.environment.image");
  EXPECT_EQ(error_field(R"({"image": "a.exr", "strength": -1})"), "config.environment.strength");
  EXPECT_EQ(error_field(R"({"image": "a.exr", "rotation_deg": "east"})"), "config.environment.rotation_deg");
  EXPECT_EQ(error_field(R"({"image": "a.exr", "gamma": 2})"), "config.environment.gamma");
  EXPECT_EQ(error_field(R"({"radiance": [1, 1, 1], "visible": "yes"})"), "config.environment.visible");
  EXPECT_EQ(error_field(R"({"radiance": [1, 1, 1], "strength": 2})"), "config.environment.strength");
}

TEST(EnvironmentSpec, AutoLightsOnlyAScenaWithoutLightsAndSaysSo) {
  std::vector<std::string> warnings;
  const std::shared_ptr<const EnvironmentLight> lit = make_environment(EnvironmentSpec{}, nullptr, false, warnings);
  ASSERT_TRUE(lit);
  EXPECT_TRUE(lit->is_uniform());
  EXPECT_EQ(lit->eval(vec3(0.3f, -0.2f, 0.9f)), vec3(kAutoEnvironmentRadiance));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("environment"), std::string::npos) << warnings[0];

  warnings.clear();
  EXPECT_FALSE(make_environment(EnvironmentSpec{}, nullptr, true, warnings));
  EXPECT_TRUE(warnings.empty());
  EXPECT_FALSE(make_environment(parse(R"("none")"), nullptr, false, warnings));
  // An explicit environment lights a scene with lights too, silently.
  const std::shared_ptr<const EnvironmentLight> u = make_environment(parse("[2, 2, 2]"), nullptr, true, warnings);
  ASSERT_TRUE(u);
  EXPECT_EQ(u->eval(vec3(0, 1, 0)), vec3(2.0f));
  EXPECT_TRUE(warnings.empty());
}

TEST(EnvironmentSpec, AnImageNeedsItsPreparedLightAndIsSharedAsGiven) {
  std::vector<std::string> warnings;
  try {
    (void)make_environment(parse(R"({"image": "sky.exr"})"), nullptr, false, warnings);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "config.environment.image");
  }
  const RgbImage map{4, 2, std::vector<float>(4 * 2 * 3, 0.5f)};
  const EnvironmentSpec spec = parse(R"({"image": "sky.exr", "strength": 2})");
  const auto image = std::make_shared<const EnvironmentLight>(image_environment(spec, map));
  EXPECT_FALSE(image->is_uniform());
  EXPECT_NEAR(image->eval(vec3(1, 0.2f, 0)).x, 1.0f, 1e-6f);  // strength 2 applied
  EXPECT_EQ(make_environment(spec, image, false, warnings), image);  // not copied: renders share one
}

TEST(RenderConfigKeys, EnvironmentAndAovsAreConfigKeys) {
  RenderConfig c = RenderConfig::from_json(json::parse(R"({"environment": [1, 0.5, 0.25], "aovs": ["depth", "albedo"]})"));
  EXPECT_EQ(c.environment.kind, EnvironmentSpec::Kind::Uniform);
  EXPECT_EQ(c.aovs, aov_bit(Aov::Depth) | aov_bit(Aov::Albedo));
  const json j = c.to_json();
  EXPECT_EQ(j["aovs"], json::parse(R"(["albedo", "depth"])"));  // in kAovs order
  EXPECT_EQ(RenderConfig::from_json(j).to_json(), j);
  EXPECT_EQ(RenderConfig().to_json()["environment"], "auto");
  EXPECT_EQ(RenderConfig().to_json()["aovs"], json::array());
}

TEST(RenderConfigKeys, AovErrorsNameTheEntry) {
  RenderConfig c;
  for (const auto& [text, field] : std::vector<std::pair<const char*, const char*>>{
           {R"(["albedo", "shadows"])", "config.aovs[1]"},
           {R"(["depth", "depth"])", "config.aovs[1]"},
           {R"("albedo")", "config.aovs"},
           {R"([3])", "config.aovs[0]"}}) {
    try {
      c.set("aovs", json::parse(text));
      ADD_FAILURE() << text << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << text;
    }
  }
  EXPECT_EQ(c.aovs, 0u);  // a failed set leaves the config as it was
}

}  // namespace
}  // namespace tessera
