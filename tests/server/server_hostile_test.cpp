// Hostile input, each case followed by a check that the server still
// serves: bodies (size, chunked, slow), JSON (malformed, deep, wrong types),
// configs (ranges, limits, unknown keys) and glTF (truncated buffers, bad
// indices, overruns, non-finite data, broken GLB chunks, huge counts,
// external URIs in inline and in named scenes).
#include "server/base64.h"
#include "support/server_fixture.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string_view>
#include <utility>

namespace tessera::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

struct Case {
  std::string name;
  json body;
  int status;
  std::string code;   ///< "" = any
  std::string field;  ///< "" = any; else a prefix the error's field must start with
};

void run_cases(TestServer& s, const std::vector<Case>& cases) {
  for (const Case& k : cases) {
    SCOPED_TRACE(k.name);
    auto c = s.client();
    auto r = post_json(c, "/v1/render", k.body);
    ASSERT_TRUE(r) << "no answer";
    EXPECT_EQ(r->status, k.status) << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
    if (!k.code.empty()) {
      EXPECT_EQ(error_code(r), k.code) << r->body;
    }
    if (!k.field.empty()) {
      EXPECT_EQ(error_field(r).rfind(k.field, 0), 0u) << "field '" << error_field(r) << "'";
    }
    expect_still_serves(s);
  }
}

/// One triangle in front of a camera, as a builder (tests corrupt its JSON).
GltfBuilder triangle() {
  GltfBuilder b;
  const int m = b.material(vec3(0.8f));
  b.node(b.mesh({{-1, -1, -3}, {1, -1, -3}, {0, 1, -3}}, {0, 1, 2}, m));
  b.perspective_camera(mat4(1.0f), 1.0f);
  return b;
}

json gltf_scene(const json& doc) { return {{"gltf", doc}}; }

/// A GLB from a JSON text and an optional BIN payload; lengths as given
/// unless overridden, to build broken containers on purpose.
std::string glb(std::string text, const std::string* bin = nullptr, int64_t json_len = -1, int64_t bin_len = -1,
                int64_t total_len = -1) {
  while (text.size() % 4) text += ' ';
  std::string out(12, '\0');
  auto put = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  put(json_len >= 0 ? uint32_t(json_len) : uint32_t(text.size()));
  put(0x4E4F534Au);
  out += text;
  if (bin) {
    put(bin_len >= 0 ? uint32_t(bin_len) : uint32_t(bin->size()));
    put(0x004E4942u);
    out += *bin;
  }
  const uint32_t header[3] = {0x46546C67u, 2u, total_len >= 0 ? uint32_t(total_len) : uint32_t(out.size())};
  std::memcpy(out.data(), header, sizeof header);
  return out;
}

json glb_scene(const std::string& bytes) {
  return {{"glb_base64", server::base64_encode(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size())}};
}

// ---- bodies ---------------------------------------------------------------

TEST(ServerHostile, BodyOverTheLimitIs413) {
  server::ServerOptions o = test_options();
  o.max_body_bytes = 64 * 1024;
  TestServer s(o);
  {
    RawConnection raw(s.port());
    ASSERT_TRUE(raw.connected());
    raw.send("POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 1000000000\r\n\r\n");
    const std::string answer = raw.read_all(5s);
    EXPECT_EQ(raw_status(answer), 413) << answer;
    EXPECT_NE(answer.find("payload_too_large"), std::string::npos) << answer;
  }
  {
    auto c = s.client();
    const std::string big(100 * 1024, ' ');
    auto r = c.Post("/v1/render", big, "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 413);
  }
  {
    // 64 MiB sent against a 64 KiB limit: the server stops reading at once,
    // so the send fails long before the end (socket buffers hold a few MiB).
    RawConnection raw(s.port());
    const size_t total = 64u << 20;
    ASSERT_TRUE(raw.send("POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: " +
                         std::to_string(total) + "\r\n\r\n"));
    const std::string chunk(1u << 20, ' ');
    size_t sent = 0;
    while (sent < total && raw.send(chunk)) sent += chunk.size();
    EXPECT_LT(sent, size_t(16u << 20)) << "the server read " << sent << " bytes of a body over its limit";
  }
  expect_still_serves(s);
}

TEST(ServerHostile, ChunkedBodiesAreReadUnderTheBodyLimit) {
  server::ServerOptions o = test_options();
  o.max_body_bytes = 16 * 1024;  // room for the tiny renders that check the server afterwards
  TestServer s(o);
  const std::string head = "POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n";
  {
    // A small body in two chunks renders like any other.
    const std::string body = render_body(inline_box()).dump();
    const size_t half = body.size() / 2;
    auto hex = [](size_t n) {
      char b[32];
      std::snprintf(b, sizeof b, "%zx", n);
      return std::string(b);
    };
    RawConnection raw(s.port());
    ASSERT_TRUE(raw.connected());
    raw.send(head + hex(half) + "\r\n" + body.substr(0, half) + "\r\n" + hex(body.size() - half) + "\r\n" +
             body.substr(half) + "\r\n0\r\n\r\n");
    const std::string answer = raw.read_all(10s);
    EXPECT_EQ(raw_status(answer), 200) << answer.substr(0, 300);
    EXPECT_NE(answer.find("image/x-exr"), std::string::npos) << answer.substr(0, 300);
  }
  {
    // 1 MiB in chunks against a 16 KiB limit: cpp-httplib 0.11.4 alone would
    // read it all; the route stops reading at the limit.
    RawConnection raw(s.port());
    ASSERT_TRUE(raw.connected());
    raw.send(head);
    const std::string chunk(64 * 1024, 'x');
    for (int i = 0; i < 16; ++i)
      if (!raw.send("10000\r\n" + chunk + "\r\n")) break;  // the server may hang up mid-way
    raw.send("0\r\n\r\n");
    const std::string answer = raw.read_all(5s);
    EXPECT_EQ(raw_status(answer), 413) << answer.substr(0, 300);
    EXPECT_NE(answer.find("Connection: close"), std::string::npos);
    EXPECT_NE(answer.find("payload_too_large"), std::string::npos);
  }
  // 411, not a parse error: no body and nothing saying how long it is, or
  // another transfer coding, which has no length the server could read.
  const std::pair<std::string, std::string> unsized[] = {
      {"POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n\r\n", "Content-Length"},
      {"POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nTransfer-Encoding: gzip\r\n\r\nxx",
       "length_required"}};
  for (const auto& [request, named] : unsized) {
    SCOPED_TRACE(request);
    RawConnection raw(s.port());
    ASSERT_TRUE(raw.connected());
    raw.send(request);
    const std::string answer = raw.read_all(5s);
    EXPECT_EQ(raw_status(answer), 411) << answer.substr(0, 300);
    EXPECT_NE(answer.find(named), std::string::npos) << answer.substr(0, 300);
  }
  expect_still_serves(s);
}

TEST(ServerHostile, AKnownPathWithTheWrongMethodIs405WithAllow) {
  TestServer s;
  auto c = s.client();
  auto r = c.Get("/v1/render");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 405);
  EXPECT_EQ(r->get_header_value("Allow"), "POST");
  EXPECT_EQ(error_code(r), "method_not_allowed");
  auto d = c.Delete("/v1/scenes");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->status, 405);
  EXPECT_EQ(d->get_header_value("Allow"), "GET");
  auto n = c.Get("/v1/nothing-here");
  ASSERT_TRUE(n);
  EXPECT_EQ(n->status, 404) << "an unknown path stays a 404";
  expect_still_serves(s);
}

TEST(ServerHostile, EveryRouteOfTheTableIsServedAndAllowsExactlyItsMethods) {
  using server::RenderServer;
  const auto concrete = [](std::string_view path) {
    std::string p(path);
    if (const size_t i = p.find("{id}"); i != std::string::npos) p.replace(i, 4, "abc");
    if (const size_t i = p.find("{file}"); i != std::string::npos) p.replace(i, 6, "app.js");
    return p;
  };
  // Each path's Allow: the methods of its routes, in the table's order.
  std::map<std::string, std::string> allow;
  for (const RenderServer::Route& r : RenderServer::routes()) {
    std::string& a = allow[concrete(r.path)];
    a += (a.empty() ? "" : ", ") + std::string(r.method);
  }
  EXPECT_EQ(allow["/v1/jobs/abc"], "GET, PATCH, DELETE");
  TestServer s;
  auto c = s.client();
  for (const RenderServer::Route& r : RenderServer::routes()) {
    const std::string method(r.method), path = concrete(r.path), label = method + " " + std::string(r.path);
    SCOPED_TRACE(label);
    EXPECT_EQ(RenderServer::allowed_methods(path), allow[path]);
    EXPECT_EQ(RenderServer::route_label(method, path), label);
    // Served: its handler answers (a 404 of a handler names the id), not routing's 404 or 405.
    httplib::Result res = method == "GET"      ? c.Get(path.c_str())
                          : method == "DELETE" ? c.Delete(path.c_str())
                          : method == "PATCH"  ? c.Patch(path.c_str(), "{}", "application/json")
                                               : c.Post(path.c_str(), "{}", "application/json");
    ASSERT_TRUE(res);
    EXPECT_NE(res->status, 405);
    EXPECT_FALSE(res->status == 404 && error_field(res) != "id") << res->body;
    // Counted under the route's label.
    EXPECT_GE(wait_metric(s, "tessera_http_requests_total{route=\"" + label + "\",code=\"" + std::to_string(res->status) + "\"}", 1.0), 1.0);
    // A method no route of the path has: 405 naming exactly the table's.
    auto put = c.Put(path.c_str(), "{}", "application/json");
    ASSERT_TRUE(put);
    EXPECT_EQ(put->status, 405);
    EXPECT_EQ(put->get_header_value("Allow"), allow[path]);
  }
  EXPECT_EQ(RenderServer::allowed_methods("/v1/nothing"), "");
  EXPECT_EQ(RenderServer::route_label("GET", "/v1/jobs/UPPER"), "other");
  EXPECT_EQ(RenderServer::route_label("PUT", "/v1/render"), "other");
}

TEST(ServerHostile, SlowClientsAreCutOffByTheReadTimeout) {
  TestServer s;  // read timeout 1 s
  for (const std::string& partial : {std::string("POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Le"),
                                    std::string("POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\n{\"sc")}) {
    SCOPED_TRACE(partial);
    RawConnection raw(s.port());
    ASSERT_TRUE(raw.connected());
    raw.send(partial);
    const auto t0 = std::chrono::steady_clock::now();
    bool closed = false;
    (void)raw.read_all(8s, &closed);
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(closed) << "the server kept a stalled connection open for " << waited << " s";
    EXPECT_LT(waited, 6.0);
    expect_still_serves(s);
  }
}

TEST(ServerHostile, FormBodiesAreRefusedWith415) {
  TestServer s;
  auto c = s.client();
  json doc = furnace_box(vec3(0.5f), vec3(0.5f)).json();
  doc["extras"] = std::string(10000, 'x');  // over cpp-httplib's 8 KiB form cap
  const std::string body = render_body(gltf_scene(doc)).dump();
  ASSERT_GT(body.size(), 8192u);
  for (const char* type : {"application/x-www-form-urlencoded", "multipart/form-data; boundary=x"}) {
    SCOPED_TRACE(type);
    auto r = c.Post("/v1/render", body, type);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 415);
    EXPECT_EQ(error_code(r), "unsupported_media_type");
    expect_still_serves(s);
  }
}

// ---- JSON -----------------------------------------------------------------

TEST(ServerHostile, MalformedDeepAndMistypedJson) {
  TestServer s;
  for (const std::string& text : {std::string("{\"scene\": {\"name\": \"cornell-bunny\"}"), std::string(""),
                                  std::string("{\"scene\": nope}"), std::string("\xff\xfe{}")}) {
    SCOPED_TRACE(text);
    auto c = s.client();
    auto r = c.Post("/v1/render", text, "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << r->body;
    EXPECT_EQ(error_code(r), "malformed_json");
    expect_still_serves(s);
  }
  {
    // 100 000 levels inside the glTF's extras: refused before anything walks it.
    const std::string deep = "{\"scene\": {\"gltf\": {\"asset\": {\"version\": \"2.0\"}, \"extras\": " + std::string(100000, '[') +
                             std::string(100000, ']') + "}}}";
    auto c = s.client();
    auto r = c.Post("/v1/render", deep, "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << r->body.substr(0, 300);
    EXPECT_EQ(error_code(r), "too_deep");
    expect_still_serves(s);
  }
  json doc = triangle().json();
  std::string text = doc.dump();
  text.insert(text.size() - 1, ",\"extras\":" + std::string(50000, '[') + std::string(50000, ']'));
  run_cases(s, {
                   {"GLB JSON chunk nested 50 000 deep", render_body(glb_scene(glb(text))), 400, "too_deep", "scene.glb_base64"},
                   {"body is an array", json::array({1, 2}), 422, "invalid", ""},
                   {"scene is a number", render_body(42), 422, "invalid", "scene"},
                   {"scene.name is a number", render_body({{"name", 5}}), 422, "invalid", "scene.name"},
                   {"scene is empty", render_body(json::object()), 422, "invalid", "scene"},
                   {"scene names two sources", render_body({{"name", "cornell-bunny"}, {"gltf", doc}}), 422, "invalid", "scene"},
                   {"scene.gltf is a string", render_body({{"gltf", "{}"}}), 422, "invalid", "scene.gltf"},
                   {"scene.glb_base64 is not base64", render_body({{"glb_base64", "%%%%"}}), 400, "malformed", "scene.glb_base64"},
                   {"scene.glb_base64 is not a GLB", render_body({{"glb_base64", "aGVsbG8gd29ybGQh"}}), 400, "malformed", "scene.glb_base64"},
                   {"config is an array", render_body(named("cornell-bunny"), json::array()), 422, "invalid", "config"},
                   {"width is a string", render_body(named("cornell-bunny"), {{"width", "32"}}), 422, "invalid", "config.width"},
                   {"spp is an object", render_body(named("cornell-bunny"), {{"spp", {{"x", 1}}}}), 422, "invalid", "config.spp"},
                   {"sampler is a number", render_body(named("cornell-bunny"), {{"sampler", 3}}), 422, "invalid", "config.sampler"},
                   {"scene missing", {{"config", tiny_config()}}, 422, "invalid", "scene"},
               });
}

// ---- configs ----------------------------------------------------------------

TEST(ServerHostile, ConfigRangesLimitsAndUnknownKeys) {
  TestServer s;  // max_pixels 256², max_samples 256² x 64, max_threads = the machine
  const json box = inline_box();
  auto cfg = [](json extra) {
    json c = tiny_config();
    c.update(extra);
    return c;
  };
  const int too_many_threads = server::ServerOptions{}.resolved_max_threads() + 1;
  run_cases(s, {
                   {"width 0", render_body(box, cfg({{"width", 0}})), 422, "invalid", "config.width"},
                   {"width -1", render_body(box, cfg({{"width", -1}})), 422, "invalid", "config.width"},
                   {"width 1e9", render_body(box, cfg({{"width", 1e9}})), 422, "invalid", "config.width"},
                   {"width 1.5", render_body(box, cfg({{"width", 1.5}})), 422, "invalid", "config.width"},
                   {"height 0", render_body(box, cfg({{"height", 0}})), 422, "invalid", "config.height"},
                   {"spp 0", render_body(box, cfg({{"spp", {0, 1}}})), 422, "invalid", "config.spp"},
                   {"tile_size 0", render_body(box, cfg({{"tile_size", 0}})), 422, "invalid", "config.tile_size"},
                   {"pixels over --max-pixels", render_body(box, cfg({{"width", 4096}, {"height", 4096}})), 422, "limit_exceeded", "config.width"},
                   {"samples over --max-samples", render_body(box, cfg({{"width", 256}, {"height", 256}, {"spp", {16, 16}}})), 422, "limit_exceeded", "config.spp"},
                   {"threads beyond the machine", render_body(box, cfg({{"threads", too_many_threads}})), 422, "limit_exceeded", "config.threads"},
                   {"depth over --max-depth", render_body(box, cfg({{"max_depth", 100000}})), 422, "limit_exceeded", "config.max_depth"},
                   {"unknown config key", render_body(box, cfg({{"bogus", 1}})), 422, "invalid", "config.bogus"},
                   {"unknown body key", {{"scene", box}, {"config", tiny_config()}, {"urgency", 9}}, 422, "invalid", "urgency"},
                   {"priority out of range", {{"scene", box}, {"config", tiny_config()}, {"priority", 101}}, 422, "invalid", "priority"},
                   {"unknown scene key", render_body({{"path", "/etc/hostname"}}), 422, "invalid", "scene.path"},
               });
  // The limit is named in the message, so a client knows which flag refused it.
  auto c = s.client();
  auto r = post_json(c, "/v1/render", render_body(box, cfg({{"width", 256}, {"height", 256}, {"spp", {16, 16}}})));
  ASSERT_TRUE(r);
  EXPECT_NE(json_of(r)["error"]["message"].get<std::string>().find("--max-samples"), std::string::npos) << r->body;
  r = post_json(c, "/v1/render", render_body(box, cfg({{"threads", too_many_threads}})));
  ASSERT_TRUE(r);
  EXPECT_NE(json_of(r)["error"]["message"].get<std::string>().find("--max-threads"), std::string::npos) << r->body;
}

// ---- glTF -----------------------------------------------------------------

TEST(ServerHostile, BrokenGltfBuffersAccessorsAndTransforms) {
  TestServer s;
  const json good = triangle().json();
  auto with = [&](const std::function<void(json&)>& f) {
    json d = good;
    f(d);
    return render_body(gltf_scene(d));
  };
  // Buffer: 3 float3 positions (36 bytes) then 3 uint32 indices (12 bytes).
  run_cases(s, {
      {"truncated buffer (byteLength beyond the data)", with([](json& d) { d["buffers"][0]["byteLength"] = 4096; }), 400, "malformed", "scene.gltf"},
      {"POSITION accessor out of range", with([](json& d) { d["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 99; }), 422, "invalid", "scene.gltf"},
      {"indices accessor out of range", with([](json& d) { d["meshes"][0]["primitives"][0]["indices"] = 99; }), 400, "malformed", "scene.gltf"},
      {"accessor count overruns its bufferView", with([](json& d) { d["accessors"][0]["count"] = 1000; }), 422, "invalid", "scene.gltf"},
      {"huge declared count", with([](json& d) { d["accessors"][0]["count"] = 1ull << 40; }), 422, "invalid", "scene.gltf"},
      {"huge declared buffer", with([](json& d) { d["buffers"][0]["byteLength"] = 1ull << 50; }), 400, "malformed", "scene.gltf"},
      {"bufferView overruns its buffer", with([](json& d) { d["bufferViews"][1]["byteLength"] = 4000; }), 422, "invalid", "scene.gltf"},
      {"bufferView offset past the end", with([](json& d) { d["bufferViews"][0]["byteOffset"] = 1ull << 33; }), 422, "invalid", "scene.gltf"},
      {"node index out of range", with([](json& d) { d["scenes"][0]["nodes"] = {0, 1, 40}; }), 422, "invalid", "scene.gltf"},
      {"node cycle", with([](json& d) { d["nodes"][0]["children"] = {0}; }), 422, "invalid", "scene.gltf"},
      {"matrix overflows to Inf", with([](json& d) {
         d["nodes"][0]["matrix"] = {1e200, 0, 0, 0, 0, 1e200, 0, 0, 0, 0, 1e200, 0, 0, 0, 0, 1};
         d["nodes"].push_back({{"children", {0}}, {"matrix", {1e200, 0, 0, 0, 0, 1e200, 0, 0, 0, 0, 1e200, 0, 0, 0, 0, 1}}});
         d["scenes"][0]["nodes"] = {2, 1};
       }), 422, "invalid", "scene.gltf"},
      {"matrix of 15 numbers", with([](json& d) { d["nodes"][0]["matrix"] = std::vector<double>(15, 1.0); }), 422, "invalid", "scene.gltf"},
      {"no scene in the document", render_body(gltf_scene({{"asset", {{"version", "2.0"}}}})), 422, "invalid", "scene.gltf"},
      {"no asset", render_body(gltf_scene({{"scenes", json::array()}})), 400, "malformed", "scene.gltf"},
  });

  // An index past the vertex count, written into the buffer itself.
  {
    GltfBuilder b;
    const int m = b.material(vec3(0.8f));
    b.node(b.mesh({{-1, -1, -3}, {1, -1, -3}, {0, 1, -3}}, {0, 1, 7}, m));
    b.perspective_camera(mat4(1.0f), 1.0f);
    run_cases(s, {{"index out of range", render_body(gltf_scene(b.json())), 422, "invalid", "scene.gltf"}});
  }
  // NaN and Inf positions: those triangles are dropped with a warning, the rest renders.
  {
    GltfBuilder b;
    const int m = b.material(vec3(0.8f));
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    b.node(b.mesh({{-1, -1, -3}, {1, -1, -3}, {0, 1, -3}, {nan, 0, -3}, {inf, 1, -3}, {0, -inf, -3}},
                  {0, 1, 2, 0, 1, 3, 4, 5, 2}, m));
    b.perspective_camera(mat4(1.0f), 1.0f);
    json d = b.json();
    d["accessors"][0]["min"] = {-1, -1, -3};  // the builder's bounds would be NaN, which JSON cannot hold
    d["accessors"][0]["max"] = {1, 1, -3};
    auto c = s.client();
    auto r = post_json(c, "/v1/render", render_body(gltf_scene(d)));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << r->body;
    const json st = json::parse(r->get_header_value("X-Tessera-Stats"));
    EXPECT_EQ(st["triangles"], 1) << st.dump();
    EXPECT_NE(st["warnings"].dump().find("non-finite"), std::string::npos) << st["warnings"].dump();
    expect_still_serves(s);
  }
  // Inf inside a GLB's JSON (1e400 parses to Inf): a non-finite transform.
  {
    json d = good;
    d["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    std::string text = d.dump();
    const std::string one = "[1,0,0,0";
    text.replace(text.find(one), one.size(), "[1e400,0,0,0");
    auto c = s.client();
    auto r = post_json(c, "/v1/render", render_body(glb_scene(glb(text))));
    ASSERT_TRUE(r);
    EXPECT_TRUE(r->status == 400 || r->status == 422) << r->status << " " << r->body;
    expect_still_serves(s);
  }
}

TEST(ServerHostile, BrokenGlbContainers) {
  TestServer s;
  // The triangle with its buffer in the GLB's BIN chunk.
  json d = triangle().json();
  const std::string b64 = d["buffers"][0]["uri"].get<std::string>().substr(std::string("data:application/octet-stream;base64,").size());
  const auto bin_bytes = *server::base64_decode(b64);
  std::string bin(bin_bytes.begin(), bin_bytes.end());
  while (bin.size() % 4) bin += '\0';
  d["buffers"][0].erase("uri");
  const std::string text = d.dump();
  {
    auto c = s.client();
    auto r = post_json(c, "/v1/render", render_body(glb_scene(glb(text, &bin))));
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << "the well-formed GLB must render: " << r->body;
  }
  const std::string empty;
  run_cases(s, {
      {"zero-sized JSON chunk", render_body(glb_scene(glb(text, &bin, 0))), 400, "malformed", "scene.glb_base64"},
      {"zero-sized BIN chunk", render_body(glb_scene(glb(text, &empty))), 400, "malformed", "scene.glb_base64"},
      {"BIN chunk shorter than the buffer", render_body(glb_scene(glb(text, &bin, -1, 4))), 400, "malformed", "scene.glb_base64"},
      {"JSON chunk length past the end", render_body(glb_scene(glb(text, &bin, 1 << 30))), 400, "malformed", "scene.glb_base64"},
      {"BIN chunk length past the end", render_body(glb_scene(glb(text, &bin, -1, 1 << 30))), 400, "malformed", "scene.glb_base64"},
      {"total length past the end", render_body(glb_scene(glb(text, &bin, -1, -1, 0xfffffff0))), 400, "malformed", "scene.glb_base64"},
      {"header only", render_body(glb_scene(std::string("glTF\x02\0\0\0\x0c\0\0\0", 12))), 400, "malformed", "scene.glb_base64"},
  });
}

/// The triangle's buffer bytes, written to a file outside any scene folder:
/// if a loader followed a URI to it, the render would succeed.
std::string write_outside_buffer(const json& doc, const std::filesystem::path& path) {
  const std::string uri = doc["buffers"][0]["uri"];
  const auto bytes = *server::base64_decode(uri.substr(uri.find(',') + 1));
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  return std::filesystem::absolute(path).string();
}

TEST(ServerHostile, ExternalUrisInInlineScenesReadNoFile) {
  TestServer s;
  const json good = triangle().json();
  const std::filesystem::path bait = std::filesystem::temp_directory_path() / ("tessera_bait_" + std::to_string(getpid()) + ".bin");
  const std::string bait_path = write_outside_buffer(good, bait);
  auto uri = [&](const std::string& u) {
    json d = good;
    d["buffers"][0]["uri"] = u;
    return render_body(gltf_scene(d));
  };
  json with_image = good;
  with_image["images"] = {{{"uri", "../../etc/hostname"}}};
  json d = good;
  d["buffers"][0]["uri"] = "../../etc/hostname";
  run_cases(s, {
      {"relative path up", uri("../../etc/hostname"), 403, "forbidden", "scene.gltf"},
      {"absolute path", uri("/etc/hostname"), 403, "forbidden", "scene.gltf"},
      {"file: URI", uri("file:///etc/hostname"), 403, "forbidden", "scene.gltf"},
      {"a file next to the server's scenes", uri("cornell-bunny.bin"), 403, "forbidden", "scene.gltf"},
      {"an absolute path to a matching buffer", uri(bait_path), 403, "forbidden", "scene.gltf"},
      {"file: URI to a matching buffer", uri("file://" + bait_path), 403, "forbidden", "scene.gltf"},
      {"image URI", render_body(gltf_scene(with_image)), 403, "forbidden", "scene.gltf"},
      {"GLB with an external buffer", render_body(glb_scene(glb(d.dump()))), 403, "forbidden", "scene.glb_base64"},
  });
  // An embedded image is not decoded (no decoder runs on the bytes), so garbage is harmless.
  json garbage = good;
  garbage["images"] = {{{"uri", "data:image/png;base64," + server::base64_encode(reinterpret_cast<const uint8_t*>("\x89PNG garbage"), 12)}}};
  auto c = s.client();
  auto r = post_json(c, "/v1/render", render_body(gltf_scene(garbage)));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  std::filesystem::remove(bait);
}

TEST(ServerHostile, NamedScenesReadOnlyTheirFolder) {
  namespace fs = std::filesystem;
  const fs::path top = fs::temp_directory_path() / ("tessera_scenes_" + std::to_string(getpid()));
  const fs::path dir = top / "scenes";
  fs::remove_all(top);
  fs::create_directories(dir / "sub");
  json good = triangle().json();
  std::ofstream(dir / "ok.gltf") << good.dump();
  // A buffer that would make the render succeed, just outside the folder.
  write_outside_buffer(good, top / "outside.bin");
  write_outside_buffer(good, dir / "inside.bin");
  json evil = good;
  evil["buffers"][0]["uri"] = "inside.bin";
  std::ofstream(dir / "external-ok.gltf") << evil.dump();
  evil["buffers"][0]["uri"] = "../outside.bin";
  std::ofstream(dir / "evil.gltf") << evil.dump();
  evil["buffers"][0]["uri"] = "../../../../../../../../etc/hostname";
  std::ofstream(dir / "evil-etc.gltf") << evil.dump();
  evil["buffers"][0]["uri"] = "sub/../../outside.bin";
  std::ofstream(dir / "evil-sub.gltf") << evil.dump();
  evil["buffers"][0]["uri"] = "missing.bin";
  std::ofstream(dir / "missing-buffer.gltf") << evil.dump();
  std::ofstream(dir / "sub" / "hidden.gltf") << good.dump();
  fs::create_symlink(fs::absolute(source_path("scenes/cornell-bunny.gltf")), dir / "link.gltf");

  server::ServerOptions o = test_options();
  o.scenes_dir = dir.string();
  {
    TestServer s(o);
    auto c = s.client();
    for (const char* name : {"ok", "external-ok"}) {
      auto ok = post_json(c, "/v1/render", render_body(named(name)));
      ASSERT_TRUE(ok);
      EXPECT_EQ(ok->status, 200) << name << ": " << ok->body;
    }
    run_cases(s, {
        {"buffer ../outside.bin", render_body(named("evil")), 403, "forbidden", ""},
        {"buffer ../../etc/hostname", render_body(named("evil-etc")), 403, "forbidden", ""},
        {"buffer sub/../../outside.bin", render_body(named("evil-sub")), 403, "forbidden", ""},
        {"a buffer that is not there", render_body(named("missing-buffer")), 400, "malformed", ""},
        {"a link out of the folder", render_body(named("link")), 403, "forbidden", "scene.name"},
        {"name with ..", render_body(named("../scenes/cornell-bunny")), 422, "invalid", "scene.name"},
        {"name with a slash", render_body(named("sub/hidden")), 422, "invalid", "scene.name"},
        {"absolute name", render_body(named("/etc/hostname")), 422, "invalid", "scene.name"},
        {"name with NUL", render_body(named(std::string("ok\0x", 4))), 422, "invalid", "scene.name"},
        {"hidden name", render_body(named(".ok")), 422, "invalid", "scene.name"},
        {"no such scene", render_body(named("missing")), 404, "not_found", "scene.name"},
    });
  }
  fs::remove_all(top);
}

TEST(ServerHostile, UnknownRoutesAndMethods) {
  TestServer s;
  auto c = s.client();
  for (const char* path : {"/ui", "/v1", "/v1/jobs/../../etc/passwd", "/ui/../../etc/passwd", "/v1/jobs/UPPER", "/etc/hostname"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
    EXPECT_EQ(error_code(r), "not_found") << path;
  }
  auto r = c.Put("/v1/render", "{}", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 405) << "a known path: the method is wrong, not the path";
  EXPECT_EQ(r->get_header_value("Allow"), "POST");
  expect_still_serves(s);
  // Hostile paths do not grow the metrics' label set.
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->body.find("etc"), std::string::npos);
  EXPECT_GE(metric(m->body, "tessera_http_requests_total{route=\"other\",code=\"404\"}"), 6.0);
}

}  // namespace
}  // namespace tessera::test
