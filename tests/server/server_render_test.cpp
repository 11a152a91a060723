// POST /v1/render end to end: the EXR that comes back decodes with
// OpenImageIO and equals the CLI's image for the same scene and config, bit
// for bit; the JSON form carries the same image; stats, metrics, scenes.
#include "server/base64.h"
#include "support/server_fixture.h"
#include "support/temp_dir.h"
#include "io/exr_io.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <OpenImageIO/imageio.h>

namespace tessera::test {
namespace {

bool same_bits(const RgbImage& a, const RgbImage& b) {
  return a.width == b.width && a.height == b.height && a.rgb.size() == b.rgb.size() &&
         std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float)) == 0;
}

/// `tessera render` on the same scene and config, read back with OpenImageIO.
RgbImage cli_render(const std::string& scene, const std::vector<std::string>& sets) {
  const std::string out = (std::filesystem::temp_directory_path() / ("tessera_cli_" + std::to_string(getpid()) + ".exr")).string();
  std::string cmd = std::string(TESSERA_BINARY) + " render " + scene + " -o " + out + " --quiet";
  for (const std::string& s : sets) cmd += " --set '" + s + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  RgbImage img = read_image(out);
  std::filesystem::remove(out);
  return img;
}

TEST(ServerRender, ExrEqualsTheCliImageBitForBit) {
  TestServer s;
  auto c = s.client();
  const nlohmann::json cfg = {{"width", 32}, {"height", 24}, {"spp", {2, 1}}, {"max_depth", 4}, {"threads", 2}};
  auto r = post_json(c, "/v1/render", render_body(named("cornell-bunny"), cfg));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/x-exr");
  const RgbImage served = decode(r->body);
  ASSERT_EQ(served.width, 32);
  ASSERT_EQ(served.height, 24);

  const RgbImage cli = cli_render(source_path("scenes/cornell-bunny.gltf"),
                                  {"width=32", "height=24", "spp=[2,1]", "max_depth=4", "threads=2"});
  EXPECT_TRUE(same_bits(served, cli)) << "the server's image differs from the CLI's";
  double sum = 0.0;
  for (float v : served.rgb) sum += v;
  EXPECT_GT(sum, 0.0) << "a lit Cornell box cannot be black";

  // The stats header is the CLI's stats document: same keys, the effective config.
  const nlohmann::json st = nlohmann::json::parse(r->get_header_value("X-Tessera-Stats"));
  EXPECT_EQ(st["config"]["width"], 32);
  EXPECT_EQ(st["config"]["threads"], 2);
  EXPECT_EQ(st["threads"], 2);
  EXPECT_GT(st["rays"]["total"].get<uint64_t>(), 32u * 24u * 2u);
  EXPECT_FALSE(st["cancelled"].get<bool>());
  for (const char* k : {"load_seconds", "build_seconds", "render_seconds", "triangle_tests", "box_tests", "hits", "tlas"})
    EXPECT_TRUE(st.contains(k)) << k;
}

TEST(ServerRender, JsonAnswerCarriesTheSameImageAndStats) {
  TestServer s;
  auto c = s.client();
  const nlohmann::json body = render_body(named("cornell-bunny"), tiny_config(16, 2));
  auto exr = post_json(c, "/v1/render", body);
  auto js = post_json(c, "/v1/render", body, {{"Accept", "application/json"}});
  ASSERT_TRUE(exr && js);
  ASSERT_EQ(js->status, 200) << js->body;
  EXPECT_EQ(js->get_header_value("Content-Type"), "application/json");
  const nlohmann::json j = nlohmann::json::parse(js->body);
  const auto bytes = server::base64_decode(j["image_exr_base64"].get<std::string>());
  ASSERT_TRUE(bytes);
  EXPECT_TRUE(same_bits(decode_exr(*bytes), decode(exr->body)));
  EXPECT_EQ(j["stats"]["config"], nlohmann::json::parse(exr->get_header_value("X-Tessera-Stats"))["config"]);
  EXPECT_EQ(j["stats"]["rays"], nlohmann::json::parse(exr->get_header_value("X-Tessera-Stats"))["rays"]);
}

TEST(ServerRender, InlineGltfAndGlbRender) {
  TestServer s;
  auto c = s.client();
  auto r = post_json(c, "/v1/render", render_body(inline_box(), tiny_config(16, 4)));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const RgbImage img = decode(r->body);
  // Furnace: albedo 0.5, emission 0.5, depth 3 → 0.5 (1 + 0.5 + 0.25 + 0.125) everywhere.
  EXPECT_NEAR(mean_of(img), 0.9375, 0.02);

  // The same document as a GLB: JSON chunk, no BIN chunk (buffers stay data: URIs).
  std::string text = furnace_box(vec3(0.5f), vec3(0.5f)).text();
  while (text.size() % 4) text += ' ';
  std::string glb(20, '\0');
  const uint32_t header[5] = {0x46546C67u, 2u, uint32_t(20 + text.size()), uint32_t(text.size()), 0x4E4F534Au};
  std::memcpy(glb.data(), header, sizeof header);
  glb += text;
  auto g = post_json(c, "/v1/render",
                     render_body({{"glb_base64", server::base64_encode(reinterpret_cast<const uint8_t*>(glb.data()), glb.size())}},
                                 tiny_config(16, 4)));
  ASSERT_TRUE(g);
  ASSERT_EQ(g->status, 200) << g->body;
  EXPECT_TRUE(same_bits(decode(g->body), img));
}

TEST(ServerRender, ScenesAreListedAndCountedInMetrics) {
  TestServer s;
  auto c = s.client();
  auto list = c.Get("/v1/scenes");
  ASSERT_TRUE(list);
  ASSERT_EQ(list->status, 200);
  bool found = false;
  const nlohmann::json scenes = nlohmann::json::parse(list->body)["scenes"];
  for (const auto& e : scenes) found |= e["name"] == "cornell-bunny";
  EXPECT_TRUE(found) << list->body;

  auto r = post_json(c, "/v1/render", render_body(named("cornell-bunny"), tiny_config()));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const uint64_t rays = nlohmann::json::parse(r->get_header_value("X-Tessera-Stats"))["rays"]["total"];
  wait_metric(s, "tessera_http_requests_total{route=\"GET /v1/scenes\",code=\"200\"}", 1.0);
  wait_metric(s, "tessera_http_requests_total{route=\"POST /v1/render\",code=\"200\"}", 1.0);
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->status, 200);
  EXPECT_EQ(metric(m->body, "tessera_rays_traced_total"), double(rays));
  EXPECT_EQ(metric(m->body, "tessera_jobs{state=\"done\"}"), 1.0);
  EXPECT_EQ(metric(m->body, "tessera_http_requests_total{route=\"POST /v1/render\",code=\"200\"}"), 1.0);
  EXPECT_EQ(metric(m->body, "tessera_http_requests_total{route=\"GET /v1/scenes\",code=\"200\"}"), 1.0);
  EXPECT_EQ(metric(m->body, "tessera_queue_length"), 0.0);
  EXPECT_GT(metric(m->body, "tessera_render_seconds_total"), 0.0);
}

TEST(ServerRender, AcceptImagePngGivesAPngOfTheRenderAndOfTheJob) {
  TestServer s;
  auto c = s.client();
  auto r = post_json(c, "/v1/render", render_body(inline_box()), {{"Accept", "image/png"}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/png");
  ASSERT_GT(r->body.size(), 8u);
  EXPECT_EQ(r->body.substr(1, 3), "PNG");
  EXPECT_FALSE(r->get_header_value("X-Tessera-Stats").empty());

  auto j = post_json(c, "/v1/jobs", render_body(inline_box()));
  ASSERT_TRUE(j);
  const nlohmann::json links = nlohmann::json::parse(j->body);
  const std::string url = links["image_png_url"];
  EXPECT_EQ(url, links["status_url"].get<std::string>() + "/image.png");
  ASSERT_EQ(wait_job(s, links["id"].get<std::string>())["state"], "done");
  auto png = c.Get(url.c_str());
  ASSERT_TRUE(png);
  ASSERT_EQ(png->status, 200) << png->body;
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(png->body.substr(1, 3), "PNG");
}

TEST(ServerRender, AnEnvironmentMapAsADataUriLightsAnInlineScene) {
  TestServer s;
  auto c = s.client();
  // A 4 × 2 map of radiance 0.5: the render of a camera-less box under it is grey, not black.
  const std::vector<uint8_t> exr = encode_exr(RgbImage{4, 2, std::vector<float>(4 * 2 * 3, 0.5f)});
  const std::string uri = "data:image/x-exr;base64," + server::base64_encode(exr.data(), exr.size());
  test::GltfBuilder b;
  const int m = b.material(vec3(0.8f));
  b.node(box_mesh(b, vec3(-1.0f), vec3(1.0f), m));
  nlohmann::json cfg = tiny_config(16, 4);
  cfg["environment"] = {{"image", uri}};
  auto r = post_json(c, "/v1/render", render_body({{"gltf", b.json()}}, cfg));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  // The sky (0.5) and the box (its furnace value 0.8 × 0.5, estimated by
  // sampling the map): the mean lies between, a few standard errors wide.
  const double mean = mean_of(decode(r->body));
  EXPECT_GT(mean, 0.4 - 0.03);
  EXPECT_LT(mean, 0.5 + 0.03);

  // A file name needs a scene folder; a broken data URI is named.
  cfg["environment"] = {{"image", "sky.exr"}};
  auto f = post_json(c, "/v1/render", render_body({{"gltf", b.json()}}, cfg));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->status, 403) << f->body;
  EXPECT_EQ(error_field(f), "config.environment.image");
  cfg["environment"] = {{"image", "data:image/x-exr;base64,@@@@"}};
  auto bad = post_json(c, "/v1/render", render_body({{"gltf", b.json()}}, cfg));
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 422) << bad->body;
  EXPECT_EQ(error_field(bad), "config.environment.image");
}

TEST(ServerRender, RepeatedJobsOnANamedSceneReuseItsBuildWithTheSameImage) {
  TestServer s;
  auto c = s.client();
  const nlohmann::json body = render_body(named("cornell-bunny"), tiny_config(16, 1));
  auto first = post_json(c, "/v1/render", body);
  auto second = post_json(c, "/v1/render", body);
  ASSERT_TRUE(first && second);
  ASSERT_EQ(first->status, 200) << first->body;
  ASSERT_EQ(second->status, 200) << second->body;
  EXPECT_TRUE(same_bits(decode(first->body), decode(second->body)));
  const nlohmann::json s1 = nlohmann::json::parse(first->get_header_value("X-Tessera-Stats"));
  const nlohmann::json s2 = nlohmann::json::parse(second->get_header_value("X-Tessera-Stats"));
  // The dispatcher builds through the cache: the first job's build was a miss, the second's a hit.
  EXPECT_LT(s2["build_seconds"].get<double>(), s1["build_seconds"].get<double>()) << s1.dump() << "\n" << s2.dump();
  EXPECT_EQ(s2["accel_cached"], true);
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(metric(m->body, "tessera_scene_cache_hits_total"), 1.0) << m->body;
  EXPECT_EQ(metric(m->body, "tessera_scene_cache_misses_total"), 1.0) << m->body;
  EXPECT_GT(metric(m->body, "tessera_scene_cache_bytes"), 0.0) << m->body;
}

TEST(ServerRender, AnInlineSceneSentAgainIsLoadedAndBuiltOnce) {
  TestServer s;
  auto c = s.client();
  const nlohmann::json box = inline_box();
  nlohmann::json other = box;
  other["gltf"]["asset"]["generator"] = "a different document";  // same geometry, other bytes
  for (const nlohmann::json& scene : {box, box, other}) {
    auto r = post_json(c, "/v1/render", render_body(scene, tiny_config(16, 1)));
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
  }
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  // The second is the first scene object again (content hash), so its build is reused; the third is new.
  EXPECT_EQ(metric(m->body, "tessera_scene_cache_hits_total"), 1.0) << m->body;
  EXPECT_EQ(metric(m->body, "tessera_scene_cache_misses_total"), 2.0) << m->body;
}

// A named scene is cached by its file's identity, not its name: the same
// path with new content renders the new content (a new build), and an
// unchanged file keeps using the cached one.
TEST(ServerRender, ANamedSceneFileChangedOnDiskIsReloaded) {
  TempDir dir;
  server::ServerOptions o = test_options();
  o.scenes_dir = dir.path().string();
  TestServer s(o);
  auto c = s.client();
  // A closed box of black walls that emit `le`: every sample of every pixel is exactly le.
  auto write_box = [&](float le) { furnace_box(vec3(0.0f), vec3(le)).write((dir / "box.gltf").string()); };
  auto render = [&](double want_mean, bool want_cached) {
    auto r = post_json(c, "/v1/render", render_body(named("box"), tiny_config(8, 1)));
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(mean_of(decode(r->body)), want_mean);
    EXPECT_EQ(nlohmann::json::parse(r->get_header_value("X-Tessera-Stats"))["accel_cached"], want_cached);
  };
  write_box(0.5f);
  render(0.5, false);
  render(0.5, true);  // unchanged: the cached scene and build
  write_box(0.25f);
  render(0.25, false);  // changed: loaded and built again
  render(0.25, true);
}

// An image environment's light (its decoded map and sampling distribution)
// is built once per map and spec and found again by later jobs, with the
// same image; another strength, a rewritten file or another map builds anew.
TEST(ServerRender, AnEnvironmentMapIsDecodedAndBuiltOncePerMapAndStrength) {
  TempDir dir;
  server::ServerOptions o = test_options();
  o.scenes_dir = dir.path().string();
  TestServer s(o);
  auto c = s.client();
  test::GltfBuilder b;
  b.node(box_mesh(b, vec3(-1.0f), vec3(1.0f), b.material(vec3(0.8f))));
  b.write((dir / "box.gltf").string());
  const std::filesystem::path sky = dir / "sky.exr";
  auto write_sky = [&](float radiance) {
    const std::vector<uint8_t> exr = encode_exr(RgbImage{8, 4, std::vector<float>(8 * 4 * 3, radiance)});
    const auto before = std::filesystem::exists(sky) ? std::filesystem::last_write_time(sky)
                                                     : std::filesystem::file_time_type::clock::now();
    std::ofstream(sky, std::ios::binary).write(reinterpret_cast<const char*>(exr.data()), std::streamsize(exr.size()));
    // A rewrite is told by size and modification time: move the time on
    // for certain, as any later write would.
    std::filesystem::last_write_time(sky, before + std::chrono::seconds(2));
  };
  struct Rendered {
    RgbImage image;
    nlohmann::json stats;
  };
  auto render = [&](const nlohmann::json& environment) {
    nlohmann::json cfg = tiny_config(16, 2);
    cfg["environment"] = environment;
    auto r = post_json(c, "/v1/render", render_body(named("box"), cfg));
    EXPECT_TRUE(r && r->status == 200) << (r ? r->body : "no answer");
    if (!r || r->status != 200) return Rendered{};
    return Rendered{decode(r->body), nlohmann::json::parse(r->get_header_value("X-Tessera-Stats"))};
  };
  write_sky(0.5f);
  const nlohmann::json file = {{"image", "sky.exr"}};
  const Rendered first = render(file), second = render(file);
  EXPECT_EQ(first.stats["environment_cached"], false) << first.stats.dump();
  EXPECT_EQ(second.stats["environment_cached"], true) << second.stats.dump();
  EXPECT_TRUE(same_bits(first.image, second.image));
  EXPECT_EQ(render({{"image", "sky.exr"}, {"strength", 2.0}}).stats["environment_cached"], false);
  write_sky(0.25f);
  const Rendered rewritten = render(file);
  EXPECT_EQ(rewritten.stats["environment_cached"], false);
  EXPECT_NEAR(mean_of(rewritten.image), 0.5 * mean_of(first.image), 1e-3 * mean_of(first.image));  // a constant map: linear
  const std::vector<uint8_t> exr = encode_exr(RgbImage{4, 2, std::vector<float>(4 * 2 * 3, 0.5f)});
  const nlohmann::json uri = {{"image", "data:image/x-exr;base64," + server::base64_encode(exr.data(), exr.size())}};
  EXPECT_EQ(render(uri).stats["environment_cached"], false);
  EXPECT_EQ(render(uri).stats["environment_cached"], true);
  EXPECT_EQ(render(nlohmann::json::array({1.0, 1.0, 1.0})).stats["environment_cached"], nullptr);  // no image
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(metric(m->body, "tessera_environment_cache_hits_total"), 2.0) << m->body;
  EXPECT_EQ(metric(m->body, "tessera_environment_cache_misses_total"), 4.0) << m->body;
}

std::string warnings_attribute(const std::string& exr_bytes, const TempDir& dir) {
  const std::string file = (dir / "job.exr").string();
  std::ofstream(file, std::ios::binary) << exr_bytes;
  auto in = OIIO::ImageInput::open(file);
  EXPECT_TRUE(in) << OIIO::geterror();
  return in ? in->spec().get_string_attribute("tessera:warnings") : "";
}

// Stats too long for an HTTP header (over 7000 bytes) are shortened there,
// their lists replaced by counts and marked truncated, while the job status
// and the EXR header keep the whole document.
TEST(ServerRender, LongStatsAreShortenedInTheHttpHeaderOnlyKeptWholeInTheStatusAndExr) {
  TempDir dir;
  TestServer s;
  auto c = s.client();
  auto box_with_extensions = [](int n) {
    GltfBuilder b = furnace_box(vec3(0.5f), vec3(0.5f));
    // Each unknown extension is one warning of ~70 bytes.
    for (int i = 0; i < n; ++i) b.use_extension("EXT_not_a_real_extension_number_" + std::to_string(1000 + i));
    return nlohmann::json{{"gltf", b.json()}};
  };
  constexpr int kMany = 200;
  const std::string id = json_of(post_json(c, "/v1/jobs", render_body(box_with_extensions(kMany))))["id"];
  const nlohmann::json st = wait_job(s, id);
  ASSERT_EQ(st["state"], "done") << st.dump();
  const nlohmann::json& full = st["stats"];
  ASSERT_GE(full["warnings"].size(), size_t(kMany));
  ASSERT_GT(full.dump().size(), 7000u);

  auto img = c.Get(("/v1/jobs/" + id + "/image.exr").c_str());
  ASSERT_TRUE(img);
  ASSERT_EQ(img->status, 200);
  const std::string header = img->get_header_value("X-Tessera-Stats");
  EXPECT_LE(header.size(), 7000u);
  const nlohmann::json shortened = nlohmann::json::parse(header);
  EXPECT_EQ(shortened["truncated"], true);
  EXPECT_FALSE(shortened.contains("warnings"));
  EXPECT_EQ(shortened["warnings_count"], full["warnings"].size());
  EXPECT_EQ(shortened["rays"], full["rays"]) << "the rest is kept";
  EXPECT_EQ(shortened["config"], full["config"]);
  // The EXR header has every warning.
  EXPECT_EQ(nlohmann::json::parse(warnings_attribute(img->body, dir)), full["warnings"]);

  // POST /v1/render shortens its header the same way.
  auto r = post_json(c, "/v1/render", render_body(box_with_extensions(kMany)));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_LE(r->get_header_value("X-Tessera-Stats").size(), 7000u);
  EXPECT_EQ(nlohmann::json::parse(r->get_header_value("X-Tessera-Stats"))["truncated"], true);
  EXPECT_EQ(nlohmann::json::parse(warnings_attribute(r->body, dir)).size(), full["warnings"].size());

  // Short stats go out whole.
  auto few = post_json(c, "/v1/render", render_body(box_with_extensions(3)));
  ASSERT_TRUE(few);
  ASSERT_EQ(few->status, 200);
  const nlohmann::json whole = nlohmann::json::parse(few->get_header_value("X-Tessera-Stats"));
  EXPECT_FALSE(whole.contains("truncated"));
  EXPECT_GE(whole["warnings"].size(), 3u);
}

// tessera_renders_total counts renders run, to the end or cancelled while
// running; a refused request and a job cancelled before it ran are none.
TEST(ServerRender, RendersTotalCountsEachRenderRun) {
  TestServer s;
  auto c = s.client();
  auto renders = [&] { return server_metric(s, "tessera_renders_total"); };
  EXPECT_EQ(renders(), 0.0);
  auto r = post_json(c, "/v1/render", render_body(inline_box()));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(renders(), 1.0);
  const std::string job = json_of(post_json(c, "/v1/jobs", render_body(named("cornell-bunny"), tiny_config())))["id"];
  EXPECT_EQ(wait_job(s, job)["state"], "done");
  EXPECT_EQ(renders(), 2.0);
  auto refused = post_json(c, "/v1/jobs", render_body(inline_box(), {{"width", 0}}));
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 422);
  EXPECT_EQ(renders(), 2.0);

  // A long job cancelled while it runs is counted; the one queued behind it, cancelled first, is not.
  const nlohmann::json slow = render_body(named("cornell-bunny"), {{"width", 256}, {"height", 256}, {"spp", {8, 8}}, {"tile_size", 8}});
  const std::string running = json_of(post_json(c, "/v1/jobs", slow))["id"];
  const std::string queued = json_of(post_json(c, "/v1/jobs", slow))["id"];
  for (int i = 0; i < 3000 && json_of(c.Get(("/v1/jobs/" + running).c_str()))["state"] != "running"; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  c.Delete(("/v1/jobs/" + queued).c_str());
  c.Delete(("/v1/jobs/" + running).c_str());
  EXPECT_EQ(wait_job(s, running)["state"], "cancelled");
  EXPECT_EQ(wait_job(s, queued)["state"], "cancelled");
  EXPECT_EQ(renders(), 3.0);
}

}  // namespace
}  // namespace tessera::test
