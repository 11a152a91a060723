// Strict JSON: a key named twice and a number no double holds are problems
// that name where they are; sibling objects may reuse keys; the tree-less
// check finds the same problems as the parse.
#include "core/strict_json.h"

#include <gtest/gtest.h>

namespace tessera {
namespace {

using Kind = JsonProblem::Kind;

JsonProblem parsed(const std::string& text) {
  nlohmann::json j;
  return parse_strict_json(text, j);
}

TEST(StrictJson, DuplicateKeysNameTheirPath) {
  for (const auto& [text, path] : std::vector<std::pair<std::string, std::string>>{
           {R"({"spp": 1, "spp": 2})", "spp"},
           {R"({"config": {"spp": [1, 2], "width": 8, "width": 9}})", "config.width"},
           {R"({"jobs": [{"a": 1}, {"b": 1, "b": 2}]})", "jobs[1].b"},
           {R"([{}, [1, {"x": 0, "x": 0}]])", "[1][1].x"},
       }) {
    for (const JsonProblem& p : {parsed(text), check_strict_json(text)}) {
      EXPECT_EQ(p.kind, Kind::DuplicateKey) << text;
      EXPECT_EQ(p.path, path) << text;
    }
  }
  EXPECT_EQ(describe_json_problem(parsed(R"({"nodes": [{}, {"mesh": 0, "mesh": 1}]})")),
            "duplicate key \"nodes[1].mesh\" (an object must name each key once)");
}

TEST(StrictJson, TheSameKeyInSiblingObjectsIsNoDuplicate) {
  const std::string text = R"({"a": {"k": 1}, "b": {"k": 2}, "c": [{"k": 3}, {"k": 4}]})";
  EXPECT_TRUE(parsed(text).ok());
  EXPECT_TRUE(check_strict_json(text).ok());
}

TEST(StrictJson, NumberOverflowNamesTheValue) {
  for (const JsonProblem& p : {parsed(R"({"clamp": 1e400})"), check_strict_json(R"({"clamp": 1e400})")}) {
    EXPECT_EQ(p.kind, Kind::NumberOverflow);
    EXPECT_EQ(p.path, "clamp");
  }
  EXPECT_EQ(parsed("[0, -1e999]").path, "[1]");
  EXPECT_EQ(describe_json_problem(parsed(R"({"spp": 1e400})")), "number 1e400 out of range at \"spp\" (it must fit a double)");
  EXPECT_TRUE(parsed(R"({"n": 1.5e300})").ok());
}

TEST(StrictJson, DepthAndSyntax) {
  EXPECT_EQ(parsed(std::string(65, '[') + std::string(65, ']')).kind, Kind::TooDeep);
  EXPECT_TRUE(parsed(std::string(64, '[') + std::string(64, ']')).ok());
  EXPECT_TRUE(check_strict_json(std::string(1000, '[') + std::string(1000, ']'), 100000).ok());
  EXPECT_EQ(parsed(R"({"a": )").kind, Kind::Malformed);
  EXPECT_EQ(check_strict_json(R"({"a": 1} trailing)").kind, Kind::Malformed);
  EXPECT_EQ(describe_json_problem(parsed("{")).rfind("invalid JSON: ", 0), 0u);
}

TEST(StrictJson, TheDocumentIsBuiltInItsOrder) {
  nlohmann::ordered_json j;
  ASSERT_TRUE(parse_strict_json(R"({"z": 1, "a": [true, null], "m": {"k": "v"}})", j).ok());
  EXPECT_EQ(j.dump(), R"({"z":1,"a":[true,null],"m":{"k":"v"}})");
  nlohmann::json plain;
  ASSERT_TRUE(parse_strict_json(R"({"n": 2.5})", plain).ok());
  EXPECT_DOUBLE_EQ(plain["n"].get<double>(), 2.5);
}

}  // namespace
}  // namespace tessera
