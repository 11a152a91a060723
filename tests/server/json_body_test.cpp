// Request bodies are parsed strictly: a key named twice and a number no
// double holds are refused naming where they are, never a 500.
#include "server/api_error.h"
#include "server/json_body.h"
#include "support/server_fixture.h"

namespace tessera::server {
namespace {

ApiError error_of(const std::string& text) {
  try {
    (void)parse_json_body(text);
  } catch (const ApiError& e) {
    return e;
  }
  return ApiError(200, "none", "parsed");
}

TEST(JsonBody, DuplicateKeysAreRefusedNamingThem) {
  const ApiError top = error_of(R"({"scene": 1, "scene": 2})");
  EXPECT_EQ(top.status(), 400);
  EXPECT_EQ(top.code(), "duplicate_key");
  EXPECT_EQ(top.field(), "scene");
  const ApiError nested = error_of(R"({"config": {"spp": [1, 2], "width": 8, "width": 9}})");
  EXPECT_EQ(nested.field(), "config.width");
  const ApiError in_array = error_of(R"({"jobs": [{"a": 1}, {"b": 1, "b": 2}]})");
  EXPECT_EQ(in_array.field(), "jobs[1].b");
  // The same key in sibling objects is no duplicate.
  EXPECT_NO_THROW((void)parse_json_body(R"({"a": {"k": 1}, "b": {"k": 2}, "c": [{"k": 3}, {"k": 4}]})"));
}

TEST(JsonBody, NumberOverflowIs422NamingTheField) {
  const ApiError e = error_of(R"({"config": {"spp": [1, 1], "clamp": 1e400}})");
  EXPECT_EQ(e.status(), 422);
  EXPECT_EQ(e.field(), "config.clamp");
  EXPECT_EQ(error_of(R"([0, -1e999])").field(), "body[1]");
}

TEST(JsonBody, MalformedAndTooDeepKeepTheirCodes) {
  EXPECT_EQ(error_of(R"({"a": )").code(), "malformed_json");
  EXPECT_EQ(error_of(R"({"a": 1} trailing)").code(), "malformed_json");
  EXPECT_EQ(error_of(std::string(65, '[') + std::string(65, ']')).code(), "too_deep");
  EXPECT_NO_THROW((void)parse_json_body(std::string(64, '[') + std::string(64, ']')));
  const Json ok = parse_json_body(R"({"n": 1.5e300, "s": "x", "a": [true, null]})");
  EXPECT_DOUBLE_EQ(ok["n"].get<double>(), 1.5e300);
  EXPECT_EQ(ok["a"].size(), 2u);
}

TEST(JsonBody, ServerAnswersDuplicateKeysWith400) {
  test::TestServer s;
  auto c = s.client();
  auto r = c.Post("/v1/jobs", R"({"scene": {"name": "cornell-bunny"}, "config": {"width": 8, "width": 16}})",
                  "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  EXPECT_EQ(test::error_field(r), "config.width");
  auto big = c.Post("/v1/jobs", R"({"scene": {"name": "cornell-bunny"}, "config": {"width": 1e400}})", "application/json");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 422) << big->body;
}

}  // namespace
}  // namespace tessera::server
