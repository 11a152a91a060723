// RenderConfig: the defaults are the profiling setup (cornell-bunny 500²,
// 3×3 spp, depth 10); every key rejects a wrong type and an out-of-range
// value, and unknown keys are rejected, each with an InputError whose field
// names the key and whose message names the value and what is allowed.
// Values are parsed from JSON text, as the CLI and the server get them
// (nlohmann parses non-negative numbers as unsigned, a case a hand-built
// json(0) would not exercise).
#include "render/render_config.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace tessera {
namespace {

using nlohmann::json;

/// Parses `{"key": value_text}` and expects an InputError naming the key,
/// quoting the value (or `shown`, the offending element of an array) and
/// saying what is allowed.
void expect_rejected(const std::string& key, const std::string& value_text, const std::string& allowed_hint,
                     const std::string& shown = {}) {
  const json j = json::parse("{\"" + key + "\": " + value_text + "}");
  try {
    (void)RenderConfig::from_json(j);
    ADD_FAILURE() << key << "=" << value_text << " was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputError::Kind::Invalid);
    EXPECT_EQ(e.field().rfind("config." + key, 0), 0u) << "field '" << e.field() << "' for " << key;
    const std::string msg = e.what();
    // The value as JSON prints it (strings keep their quotes).
    EXPECT_NE(msg.find(shown.empty() ? json::parse(value_text).dump() : shown), std::string::npos) << msg;
    EXPECT_NE(msg.find(allowed_hint), std::string::npos) << "'" << msg << "' lacks '" << allowed_hint << "'";
  }
  // The same through set(), as --set applies it.
  RenderConfig c;
  EXPECT_THROW(c.set(key, json::parse(value_text)), InputError) << key << "=" << value_text;
}

RenderConfig expect_accepted(const std::string& key, const std::string& value_text) {
  RenderConfig c;
  EXPECT_NO_THROW(c.set(key, json::parse(value_text))) << key << "=" << value_text;
  return c;
}

TEST(RenderConfig, DefaultsAreTheSeedSetup) {
  const RenderConfig c;
  EXPECT_EQ(c.width, 500);
  EXPECT_EQ(c.height, 500);
  EXPECT_EQ(c.spp, (std::array<int, 2>{3, 3}));
  EXPECT_EQ(c.light_samples, (std::array<int, 2>{1, 1}));
  EXPECT_EQ(c.max_depth, 10);
  EXPECT_TRUE(c.nee_at_max_depth);
  EXPECT_EQ(c.tlas, TlasMode::Auto);  // the cost model decides (accel.cpp)
  EXPECT_EQ(c.accel, kDefaultAccel);  // the fastest layout for the build's ISA
  EXPECT_EQ(c.threads, 1);
  EXPECT_EQ(c.sampler, SamplerType::HaltonOwen);
  EXPECT_EQ(c.seed, 0u);
  EXPECT_EQ(c.tile_size, 32);
  EXPECT_EQ(c.rr_depth, 0);
  // An empty object keeps all of them.
  const RenderConfig e = RenderConfig::from_json(json::object());
  EXPECT_EQ(e.to_json(), c.to_json());
}

TEST(RenderConfig, EveryKeyRoundTripsThroughJson) {
  RenderConfig c;
  c.width = 17;
  c.height = 9;
  c.spp = {2, 5};
  c.light_samples = {3, 1};
  c.max_depth = 4;
  c.nee_at_max_depth = false;
  c.tlas = TlasMode::On;
  c.accel = AccelType::Bvh2;
  c.threads = 0;
  c.sampler = SamplerType::Independent;
  c.seed = 123456789012ull;
  c.tile_size = 7;
  c.tile_order = TileOrder::Spiral;
  c.rr_depth = 3;
  c.clamp = 10.0f;
  c.scene_index = 2;
  c.half_float = true;
  const json j = json::parse(c.to_json().dump());
  EXPECT_EQ(RenderConfig::from_json(j).to_json(), c.to_json());
}

TEST(RenderConfig, ValidValuesAreAccepted) {
  EXPECT_EQ(expect_accepted("width", "1").width, 1);
  EXPECT_EQ(expect_accepted("width", "640.0").width, 640);  // an integral float is an integer
  EXPECT_EQ(expect_accepted("spp", "[1, 1]").spp, (std::array<int, 2>{1, 1}));
  EXPECT_EQ(expect_accepted("spp", "[2, 5]").spp, (std::array<int, 2>{2, 5}));
  EXPECT_EQ(expect_accepted("spp", "4").spp, (std::array<int, 2>{4, 1}));  // a number is N samples on one axis
  // 0 is kept as given and resolves to the hardware threads when rendering.
  const RenderConfig t0 = expect_accepted("threads", "0");
  EXPECT_EQ(t0.threads, 0);
  EXPECT_EQ(t0.resolved_threads(), std::max(1, int(std::thread::hardware_concurrency())));
  EXPECT_EQ(expect_accepted("threads", "3").resolved_threads(), 3);
  EXPECT_EQ(expect_accepted("max_depth", "0").max_depth, 0);
  EXPECT_EQ(expect_accepted("rr_depth", "0").rr_depth, 0);
  EXPECT_EQ(expect_accepted("scene_index", "-1").scene_index, -1);
  EXPECT_EQ(expect_accepted("seed", "18446744073709551615").seed, 18446744073709551615ull);
  EXPECT_EQ(expect_accepted("clamp", "0").clamp, 0.0f);
  EXPECT_EQ(expect_accepted("clamp", "2.5").clamp, 2.5f);
  for (const NamedValue<SamplerType>& s : kSamplers)
    EXPECT_EQ(expect_accepted("sampler", "\"" + std::string(s.name) + "\"").sampler, s.value) << s.name;
  for (const char* s : {"\"off\"", "\"on\"", "\"auto\""}) expect_accepted("tlas", s);
  for (const char* s : {"\"bvh2\"", "\"bvh4\"", "\"bvh8\""}) expect_accepted("accel", s);
  for (const char* s : {"\"row-major\"", "\"morton\"", "\"spiral\""}) expect_accepted("tile_order", s);
}

TEST(RenderConfig, IntegerKeysRejectWrongTypesAndRanges) {
  struct K {
    const char* key;
    const char* too_small;
    const char* too_big;
  };
  for (const K& k : {K{"width", "0", "65537"}, K{"height", "0", "100000"}, K{"max_depth", "-1", "100001"},
                     K{"threads", "-1", "1025"}, K{"tile_size", "0", "4097"}, K{"rr_depth", "-1", "100001"},
                     K{"scene_index", "-2", "1048577"}}) {
    expect_rejected(k.key, k.too_small, "an integer in [");
    expect_rejected(k.key, k.too_big, "an integer in [");
    expect_rejected(k.key, "\"12\"", "an integer in [");
    expect_rejected(k.key, "2.5", "an integer in [");
    expect_rejected(k.key, "true", "an integer in [");
    expect_rejected(k.key, "null", "an integer in [");
    expect_rejected(k.key, "[1]", "an integer in [");
    expect_rejected(k.key, "1e300", "an integer in [");
  }
  // The message states the range.
  expect_rejected("width", "0", "[1, 65536]");
  expect_rejected("tile_size", "0", "[1, 4096]");
}

TEST(RenderConfig, PairKeysRejectWrongShapesAndRanges) {
  for (const char* key : {"spp", "light_samples"}) {
    expect_rejected(key, "[1, 2, 3]", "[X, Y]");
    expect_rejected(key, "[]", "[X, Y]");
    expect_rejected(key, "\"3x3\"", "[X, Y]");
    expect_rejected(key, "{\"x\": 1}", "[X, Y]");
    // An element's error names the element (config.spp[1]) and its value.
    expect_rejected(key, "[0, 1]", "an integer in [1, ", "got 0");
    expect_rejected(key, "[1, 0]", "an integer in [1, ", "got 0");
    expect_rejected(key, "[-1, 2]", "an integer in [1, ", "got -1");
    expect_rejected(key, "[1.5, 2]", "an integer in [1, ", "got 1.5");
    expect_rejected(key, "0", "an integer in [1, ");
  }
  expect_rejected("light_samples", "[65, 1]", "[1, 64]", "got 65");
  expect_rejected("spp", "[8192, 8192]", "2^24");
}

TEST(RenderConfig, BooleanKeysRejectNonBooleans) {
  for (const char* key : {"nee_at_max_depth", "half_float"}) {
    expect_rejected(key, "1", "true or false");
    expect_rejected(key, "\"true\"", "true or false");
    expect_rejected(key, "null", "true or false");
  }
}

TEST(RenderConfig, EnumKeysNameTheirChoices) {
  expect_rejected("tlas", "\"yes\"", "\"off\", \"on\" or \"auto\"");
  expect_rejected("accel", "\"bvh16\"", "\"bvh2\", \"bvh4\" or \"bvh8\"");
  expect_rejected("accel", "8", "\"bvh2\", \"bvh4\" or \"bvh8\"");
  expect_rejected("tlas", "true", "\"off\", \"on\" or \"auto\"");
  expect_rejected("tlas", "\"OFF\"", "\"off\"");
  expect_rejected("sampler", "\"sobol\"", "\"halton-owen\"");
  expect_rejected("sampler", "3", "\"independent\"");
  expect_rejected("tile_order", "\"random\"", "\"row-major\", \"morton\" or \"spiral\"");
}

TEST(RenderConfig, SeedAndClampRanges) {
  expect_rejected("seed", "-1", "a non-negative integer");
  expect_rejected("seed", "1.5", "a non-negative integer");
  expect_rejected("seed", "\"7\"", "a non-negative integer");
  expect_rejected("clamp", "-0.5", "a finite number >= 0");
  expect_rejected("clamp", "\"1\"", "a finite number >= 0");
  // Finite as a double but infinite as the float it is stored in.
  expect_rejected("clamp", "1e39", "a finite number >= 0");
}

TEST(RenderConfig, UnknownKeysAreRejectedWithTheAllowedList) {
  for (const char* key : {"spp_x", "Width", "samples", ""}) {
    const json j = json{{key, 1}};
    try {
      (void)RenderConfig::from_json(j);
      ADD_FAILURE() << "unknown key '" << key << "' accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), std::string("config.") + key);
      const std::string msg = e.what();
      EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
      EXPECT_NE(msg.find("width"), std::string::npos) << msg;  // the allowed keys are listed
      EXPECT_NE(msg.find("tile_order"), std::string::npos) << msg;
    }
  }
}

TEST(RenderConfig, TheAllowedKeysAreTheKeyTable) {
  const std::vector<std::string_view> keys = RenderConfig::keys();
  EXPECT_EQ(std::set<std::string_view>(keys.begin(), keys.end()).size(), keys.size()) << "a key twice";
  // The unknown-key message lists exactly the table, in its order.
  std::string listed;
  try {
    RenderConfig().set("no_such_key", 1);
    ADD_FAILURE() << "unknown key accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    const std::string open = "(allowed: ";
    const size_t a = msg.find(open), b = msg.rfind(')');
    ASSERT_TRUE(a != std::string::npos && b != std::string::npos && b > a) << msg;
    listed = msg.substr(a + open.size(), b - a - open.size());
  }
  std::string expected;
  for (std::string_view k : keys) expected += (expected.empty() ? "" : ", ") + std::string(k);
  EXPECT_EQ(listed, expected);
  // to_json writes every key but the old name render_path, and set()
  // takes back what it wrote, under each name.
  const RenderConfig c;
  const json j = c.to_json();
  std::set<std::string> written;
  for (const auto& [k, v] : j.items()) written.insert(k);
  std::set<std::string> table(keys.begin(), keys.end());
  table.erase("render_path");
  EXPECT_EQ(written, table);
  for (std::string_view k : keys) {
    RenderConfig d;
    const std::string name(k);
    EXPECT_NO_THROW(d.set(name, j.at(name == "render_path" ? "variant" : name))) << name;
    EXPECT_EQ(d.to_json(), j) << name;
  }
}

TEST(RenderConfig, ChoiceKeysListTheirTables) {
  expect_rejected("sampler", "\"sobol\"", quoted_choices(kSamplers));
  expect_rejected("tile_order", "\"random\"", quoted_choices(kTileOrders));
  for (const NamedValue<SamplerType>& s : kSamplers) {
    RenderConfig c;
    c.set("sampler", std::string(s.name));
    EXPECT_EQ(c.sampler, s.value);
    EXPECT_EQ(c.to_json()["sampler"], std::string(s.name));
  }
  for (const NamedValue<TileOrder>& o : kTileOrders) {
    RenderConfig c;
    c.set("tile_order", std::string(o.name));
    EXPECT_EQ(c.tile_order, o.value);
    EXPECT_EQ(c.to_json()["tile_order"], std::string(o.name));
  }
}

TEST(RenderConfig, VariantAndItsOldNameRenderPathAreOneKey) {
  EXPECT_EQ(RenderConfig().to_json()["variant"], "auto");
  std::vector<std::string> names{"auto"};
  for (const RenderVariant& v : kRenderVariants) names.push_back(v.name);
  for (const std::string& name : names) {
    RenderConfig a, b;
    a.set("variant", name);
    b.set("render_path", name);
    EXPECT_EQ(a.variant, name);
    EXPECT_EQ(b.variant, name);
    EXPECT_EQ(a.to_json(), b.to_json()) << name;
    EXPECT_EQ(a.to_json()["variant"], name);
    EXPECT_FALSE(a.to_json().contains("render_path")) << "only the new name is written";
  }
  EXPECT_EQ(RenderConfig::from_json(json{{"render_path", "full"}}).to_json(),
            RenderConfig::from_json(json{{"variant", "full"}}).to_json());
  // Later keys win, whichever name they use.
  EXPECT_EQ(RenderConfig::from_json(json::parse(R"({"variant": "pbr"})")).variant, "pbr");
  RenderConfig c;
  c.set("variant", "pbr");
  c.set("render_path", "lambert");
  EXPECT_EQ(c.variant, "lambert");
  // An error names the key as given, and lists "auto" and every variant.
  for (const char* key : {"variant", "render_path"}) {
    expect_rejected(key, "\"fastest\"", "\"auto\", \"lambert\"");
    expect_rejected(key, "3", "\"full\"");
    expect_rejected(key, "null", "\"pbr\"");
  }
}

TEST(RenderConfig, NonObjectDocumentIsRejected) {
  for (const char* text : {"[]", "3", "\"width\"", "null"}) {
    try {
      (void)RenderConfig::from_json(json::parse(text));
      ADD_FAILURE() << text << " accepted as a config";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "config");
      EXPECT_NE(std::string(e.what()).find("JSON object"), std::string::npos) << e.what();
    }
  }
}

TEST(RenderConfig, SetOverridesInOrderAndLaterKeysWin) {
  RenderConfig c = RenderConfig::from_json(json::parse(R"({"width": 100, "spp": [2, 2]})"));
  c.set("width", json::parse("200"));
  EXPECT_EQ(c.width, 200);
  EXPECT_EQ(c.spp, (std::array<int, 2>{2, 2}));
  EXPECT_EQ(c.height, 500);
  // A failed set leaves the config as it was.
  EXPECT_THROW(c.set("width", json::parse("0")), InputError);
  EXPECT_EQ(c.width, 200);
}

}  // namespace
}  // namespace tessera
