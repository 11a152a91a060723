// The config key "adaptive": its forms, its round trip through the config,
// and an error naming the member for each bad value.
#include "render/render_config.h"

#include <gtest/gtest.h>

namespace tessera {
namespace {

using nlohmann::json;

std::string field_of(const std::string& value) {
  try {
    RenderConfig().set("adaptive", json::parse(value));
  } catch (const InputError& e) {
    return e.field();
  }
  return "(accepted)";
}

TEST(AdaptiveSpec, OffByDefaultAndByNullOrFalse) {
  EXPECT_FALSE(RenderConfig().adaptive.enabled());
  EXPECT_FALSE(RenderConfig().progressive());
  for (const char* off : {"null", "false"}) {
    RenderConfig c;
    c.set("adaptive", json::parse(off));
    EXPECT_FALSE(c.adaptive.enabled()) << off;
  }
  EXPECT_TRUE(RenderConfig().to_json().at("adaptive").is_null());
}

TEST(AdaptiveSpec, ObjectSetsEachMemberAndDefaultsTheRest) {
  RenderConfig c;
  c.set("adaptive", json::parse(R"({"threshold": 0.02})"));
  EXPECT_EQ(c.adaptive.threshold, 0.02);
  EXPECT_EQ(c.adaptive.min_spp, 16u);
  EXPECT_EQ(c.adaptive.max_spp, 1024u);
  EXPECT_TRUE(c.progressive());
  c.set("adaptive", json::parse(R"({"threshold": 0.5, "min_spp": 2, "max_spp": 2})"));
  EXPECT_EQ(c.adaptive.min_spp, 2u);
  EXPECT_EQ(c.adaptive.max_spp, 2u);
  const RenderConfig back = RenderConfig::from_json(json::parse(c.to_json().dump()));
  EXPECT_EQ(back.adaptive, c.adaptive);
}

TEST(AdaptiveSpec, BadValuesNameTheirMember) {
  EXPECT_EQ(field_of(R"({})"), "config.adaptive.threshold");
  EXPECT_EQ(field_of(R"({"threshold": 0})"), "config.adaptive.threshold");
  EXPECT_EQ(field_of(R"({"threshold": -1})"), "config.adaptive.threshold");
  EXPECT_EQ(field_of(R"({"threshold": "0.1"})"), "config.adaptive.threshold");
  EXPECT_EQ(field_of(R"({"threshold": 0.1, "min_spp": 1})"), "config.adaptive.min_spp");
  EXPECT_EQ(field_of(R"({"threshold": 0.1, "min_spp": 2.5})"), "config.adaptive.min_spp");
  EXPECT_EQ(field_of(R"({"threshold": 0.1, "max_spp": 16777217})"), "config.adaptive.max_spp");
  EXPECT_EQ(field_of(R"({"threshold": 0.1, "min_spp": 64, "max_spp": 32})"), "config.adaptive.max_spp");
  EXPECT_EQ(field_of(R"({"threshold": 0.1, "thresold": 0.2})"), "config.adaptive.thresold");
  EXPECT_EQ(field_of(R"(true)"), "config.adaptive");
  EXPECT_EQ(field_of(R"(0.1)"), "config.adaptive");
  // A failed set leaves the config as it was.
  RenderConfig c;
  c.set("adaptive", json::parse(R"({"threshold": 0.1})"));
  EXPECT_THROW(c.set("adaptive", json::parse(R"({"threshold": 0})")), InputError);
  EXPECT_EQ(c.adaptive.threshold, 0.1);
}

}  // namespace
}  // namespace tessera
