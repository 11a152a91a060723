// Textures: sRGB decoding, bilinear filtering and wrap modes, the texture
// transform, decoding through the loader (data URIs, buffer views, files
// beside the scene; only what is used; limits), and renders of a checkerboard.
#include "scheduler/render_scene.h"
#include "support/small_render.h"
#include "support/test_scenes.h"
#include "scene/texture.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string_view>
#include <utility>

namespace tessera {
namespace {

using nlohmann::json;

TEST(Srgb, TableMatchesTheTransferFunction) {
  EXPECT_EQ(kSrgbToLinear[0], 0.0f);
  EXPECT_FLOAT_EQ(kSrgbToLinear[255], 1.0f);
  EXPECT_NEAR(kSrgbToLinear[128], 0.2158605f, 1e-6f);
  EXPECT_NEAR(kSrgbToLinear[10], 10.0f / 255.0f / 12.92f, 1e-7f);  // the linear toe
  for (int i = 1; i < 256; ++i) EXPECT_GT(kSrgbToLinear[size_t(i)], kSrgbToLinear[size_t(i - 1)]);
}

/// A 2×1 image: texel 0 black, texel 1 white (alpha 255).
TextureImage ramp() {
  TextureImage t;
  t.width = 2;
  t.height = 1;
  t.rgba = {0, 0, 0, 255, 255, 255, 255, 255};
  return t;
}

float at(const TextureImage& t, TextureWrap w, float u, bool nearest = false) {
  TextureSlot s;
  s.wrap_s = s.wrap_t = w;
  s.nearest = nearest;
  return sample_texture(t, s, vec2(u, 0.5f)).x;
}

TEST(TextureSampling, BilinearBetweenTexelCentres) {
  const TextureImage t = ramp();
  EXPECT_NEAR(at(t, TextureWrap::Clamp, 0.25f), 0.0f, 1e-6f);  // texel centres
  EXPECT_NEAR(at(t, TextureWrap::Clamp, 0.75f), 1.0f, 1e-6f);
  EXPECT_NEAR(at(t, TextureWrap::Clamp, 0.5f), 0.5f, 1e-6f);
  EXPECT_NEAR(at(t, TextureWrap::Clamp, 0.375f), 0.25f, 1e-6f);
  EXPECT_NEAR(at(t, TextureWrap::Clamp, 0.49f, true), 0.0f, 1e-6f);
  EXPECT_NEAR(at(t, TextureWrap::Clamp, 0.51f, true), 1.0f, 1e-6f);
  // Filtering happens after sRGB decoding: halfway is the mean of linear values.
  TextureImage g = ramp();
  g.rgba[0] = g.rgba[1] = g.rgba[2] = 128;
  TextureSlot s;
  s.srgb = true;
  EXPECT_NEAR(sample_texture(g, s, vec2(0.5f, 0.5f)).x, 0.5f * (kSrgbToLinear[128] + 1.0f), 1e-6f);
  EXPECT_NEAR(sample_texture(g, s, vec2(0.5f, 0.5f)).w, 1.0f, 1e-6f);  // alpha is never sRGB
}

TEST(TextureSampling, WrapModes) {
  const TextureImage t = ramp();
  // Repeat: period 1, and the edge blends the last texel with the first.
  EXPECT_NEAR(at(t, TextureWrap::Repeat, 3.25f), 0.0f, 1e-5f);
  EXPECT_NEAR(at(t, TextureWrap::Repeat, -0.25f), 1.0f, 1e-5f);
  EXPECT_NEAR(at(t, TextureWrap::Repeat, 0.0f), 0.5f, 1e-5f);
  // Clamp: the edge texel forever.
  EXPECT_NEAR(at(t, TextureWrap::Clamp, 0.0f), 0.0f, 1e-6f);
  EXPECT_NEAR(at(t, TextureWrap::Clamp, 7.5f), 1.0f, 1e-6f);
  EXPECT_NEAR(at(t, TextureWrap::Clamp, -3.0f), 0.0f, 1e-6f);
  // Mirrored repeat: [1, 2) runs backwards.
  EXPECT_NEAR(at(t, TextureWrap::Mirror, 1.25f), 1.0f, 1e-5f);
  EXPECT_NEAR(at(t, TextureWrap::Mirror, 1.75f), 0.0f, 1e-5f);
  EXPECT_NEAR(at(t, TextureWrap::Mirror, -0.25f), 0.0f, 1e-5f);
  EXPECT_NEAR(at(t, TextureWrap::Mirror, 1.0f), 1.0f, 1e-5f);
  // Whatever the UVs, no index leaves the image (NaN and huge values included).
  for (float u : {1e30f, -1e30f, std::nanf(""), kInfinity})
    for (TextureWrap w : {TextureWrap::Repeat, TextureWrap::Clamp, TextureWrap::Mirror}) {
      const float v = at(t, w, u);
      EXPECT_TRUE(v >= 0.0f && v <= 1.0f);
    }
}

/// A one-texture material on an emissive unit: emissive = factor × texture.
json emissive_textured(int texture, const json& texinfo_extra = json::object()) {
  json info = {{"index", texture}};
  for (const auto& [k, v] : texinfo_extra.items()) info[k] = v;
  return {{"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 0, 1}}, {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}},
          {"emissiveFactor", {1, 1, 1}},
          {"emissiveTexture", info}};
}

/// The quad [-1,1]² at z = 0 facing +z with glTF UVs ((0,0) top-left), seen
/// by an orthographic camera that it exactly fills.
test::GltfBuilder quad_scene(int material) {
  test::GltfBuilder b;
  test::PrimitiveSpec p;
  p.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  p.uv0 = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  p.indices = {0, 1, 2, 0, 2, 3};
  p.material = material;
  b.node(b.mesh({p}));
  b.orthographic_camera(glm::translate(mat4(1.0f), vec3(0, 0, 1)), 1.0f, 1.0f);
  return b;
}

/// quad_scene(0) whose material emits texture 0, the image embedded from
/// `image_args` (as GltfBuilder::image takes them).
template <class... ImageArgs>
test::GltfBuilder emissive_quad(ImageArgs&&... image_args) {
  test::GltfBuilder q = quad_scene(0);
  q.image(std::forward<ImageArgs>(image_args)...);
  q.texture(0);
  q.material_json(emissive_textured(0));
  return q;
}

/// The same with the image referenced by `uri`.
test::GltfBuilder emissive_quad_uri(const std::string& uri) {
  test::GltfBuilder q = quad_scene(0);
  q.image_uri(uri);
  q.texture(0);
  q.material_json(emissive_textured(0));
  return q;
}

/// Whether some warning of `s` contains every one of `parts`.
bool warned(const Scene& s, std::initializer_list<std::string_view> parts) {
  for (const std::string& w : s.warnings) {
    bool all = true;
    for (std::string_view part : parts) all = all && w.find(part) != std::string::npos;
    if (all) return true;
  }
  return false;
}

/// 4×4 checker: even cells 230, odd cells 40 (sRGB codes), opaque.
std::vector<uint8_t> checker_pixels() {
  std::vector<uint8_t> px;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      const uint8_t v = (x + y) % 2 ? 40 : 230;
      px.insert(px.end(), {v, v, v, 255});
    }
  return px;
}


TEST(TextureRender, CheckerboardOnAQuad) {
  test::GltfBuilder q = quad_scene(0);
  q.image(test::encode_png(4, 4, 4, checker_pixels()));
  q.texture(0, q.sampler(10497, 10497, 9728));  // nearest: crisp cells
  q.material_json(emissive_textured(0));
  const Scene scene = q.load();
  ASSERT_EQ(scene.textures.size(), 1u);
  const RenderResult r = test::render_square(scene, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const int cell = (x / 8 + y / 8) % 2;
      const float expected = kSrgbToLinear[cell ? 40 : 230];
      ASSERT_NEAR(r.film.at(x, y).mean(0), expected, 1e-5) << x << "," << y;
    }
  EXPECT_EQ(r.stats.textures, 1u);
  EXPECT_EQ(r.stats.texture_bytes, 4u * 4u * 4u);
  EXPECT_NE(r.stats.variant.find("textured"), std::string::npos);
}

TEST(TextureRender, BilinearMagnificationBlendsInLinearSpace) {
  test::GltfBuilder q = quad_scene(0);
  q.image(test::encode_png(4, 4, 4, checker_pixels()));
  q.texture(0, q.sampler(33071, 33071, 9729));  // clamp, linear
  q.material_json(emissive_textured(0));
  const RenderResult r = test::render_square(q.load(), 32, 0, 8);
  // Texel centres sit at pixel edges 3|4, 11|12, ...; between two centres the
  // value is their linear-space mean (stratified samples average to the
  // pixel centre, where the bilinear ramp is linear).
  const float hi = kSrgbToLinear[230], lo = kSrgbToLinear[40];
  const double mid = r.film.at(7, 3).mean(0) + r.film.at(8, 3).mean(0);  // straddles the centre between cells
  EXPECT_NEAR(mid / 2.0, 0.5 * (hi + lo), 0.02);
  // Clamped corner: the corner texel itself.
  EXPECT_NEAR(r.film.at(0, 0).mean(0), hi, 0.01);
}

TEST(TextureRender, TextureTransformShiftsThePattern) {
  test::GltfBuilder q = quad_scene(0);
  q.image(test::encode_png(4, 4, 4, checker_pixels()));
  q.texture(0, q.sampler(10497, 10497, 9728));
  q.use_extension("KHR_texture_transform");
  q.material_json(emissive_textured(0, {{"extensions", {{"KHR_texture_transform", {{"offset", {0.25, 0.0}}}}}}}));
  const RenderResult r = test::render_square(q.load(), 32);
  for (int y = 0; y < 32; y += 3)
    for (int x = 0; x < 32; x += 3) {
      const int cell = ((x / 8 + 1) + y / 8) % 2;  // one cell along u
      ASSERT_NEAR(r.film.at(x, y).mean(0), kSrgbToLinear[cell ? 40 : 230], 1e-5) << x << "," << y;
    }
}

TEST(TextureTransform, OffsetRotationScaleAsImplementationsDo) {
  test::GltfBuilder q = quad_scene(0);
  q.image(test::encode_png(4, 4, 4, checker_pixels()));
  q.texture(0);
  q.material_json(emissive_textured(
      0, {{"extensions", {{"KHR_texture_transform", {{"offset", {0.5, 0.25}}, {"rotation", kPi / 2}, {"scale", {2.0, 3.0}}}}}}}));
  const Scene s = q.load();
  const TextureSlot& slot = s.materials[0].emissive_tex;
  ASSERT_TRUE(slot.has_transform);
  // uv' = T·R·S·uv with R = [[cos, sin], [−sin, cos]] (glTF issue #1563):
  // (1, 0) → scale (2, 0) → rotate (0, −2) → offset (0.5, −1.75).
  const vec2 a = slot.transform(vec2(1.0f, 0.0f));
  EXPECT_NEAR(a.x, 0.5f, 1e-5f);
  EXPECT_NEAR(a.y, -1.75f, 1e-5f);
  const vec2 b = slot.transform(vec2(0.0f, 1.0f));  // (0, 3) → (3, 0) → (3.5, 0.25)
  EXPECT_NEAR(b.x, 3.5f, 1e-5f);
  EXPECT_NEAR(b.y, 0.25f, 1e-5f);
}

TEST(TextureLoad, ColourSpacesPerSlot) {
  test::GltfBuilder q = quad_scene(0);
  q.image(test::encode_png(4, 4, 4, checker_pixels()));
  q.texture(0);
  q.material_json({{"pbrMetallicRoughness",
                    {{"baseColorTexture", {{"index", 0}}}, {"metallicRoughnessTexture", {{"index", 0}}}}},
                   {"normalTexture", {{"index", 0}, {"scale", 0.5}}},
                   {"emissiveTexture", {{"index", 0}}},
                   {"emissiveFactor", {1, 1, 1}}});
  const Scene s = q.load();
  ASSERT_EQ(s.textures.size(), 1u);  // one image, decoded once for four slots
  const Material& m = s.materials[0];
  EXPECT_TRUE(m.base_color_tex.srgb);
  EXPECT_TRUE(m.emissive_tex.srgb);
  EXPECT_FALSE(m.metallic_roughness_tex.srgb);
  EXPECT_FALSE(m.normal_tex.srgb);
  EXPECT_FLOAT_EQ(m.normal_scale, 0.5f);
  EXPECT_FALSE(m.lambert);  // a metallic-roughness texture means GGX
}

TEST(TextureLoad, ChannelLayoutsBecomeRgba) {
  const std::vector<std::pair<int, std::vector<uint8_t>>> cases = {
      {1, {10, 20}}, {2, {10, 100, 20, 200}}, {3, {1, 2, 3, 4, 5, 6}}, {4, {1, 2, 3, 4, 5, 6, 7, 8}}};
  for (const auto& [ch, px] : cases) {
    test::GltfBuilder q = emissive_quad(test::encode_png(2, 1, ch, px), "image/png", test::ImageStore::BufferView);
    const Scene s = q.load();
    ASSERT_EQ(s.textures.size(), 1u) << ch;
    const std::vector<uint8_t>& t = s.textures[0].rgba;
    ASSERT_EQ(t.size(), 8u);
    for (int i = 0; i < 2; ++i) {
      const uint8_t* p = &t[size_t(i) * 4];
      switch (ch) {
        case 1: EXPECT_TRUE(p[0] == px[size_t(i)] && p[1] == px[size_t(i)] && p[2] == px[size_t(i)] && p[3] == 255); break;
        case 2: EXPECT_TRUE(p[0] == px[size_t(2 * i)] && p[2] == px[size_t(2 * i)] && p[3] == px[size_t(2 * i + 1)]); break;
        case 3: EXPECT_TRUE(p[0] == px[size_t(3 * i)] && p[2] == px[size_t(3 * i + 2)] && p[3] == 255); break;
        default: EXPECT_TRUE(p[0] == px[size_t(4 * i)] && p[3] == px[size_t(4 * i + 3)]); break;
      }
    }
  }
}

TEST(TextureLoad, SixteenBitImagesAreQuantisedWithANote) {
  test::GltfBuilder q = emissive_quad(test::encode_png16(2, 1, {0, 65535}));
  const Scene s = q.load();
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(s.textures[0].rgba[0], 0);
  EXPECT_EQ(s.textures[0].rgba[4], 255);
  EXPECT_TRUE(warned(s, {"quantised to 8"}));
}

TEST(TextureLoad, OnlyUsedImagesAreDecoded) {
  test::GltfBuilder q = quad_scene(0);
  q.image(test::encode_png(4, 4, 4, checker_pixels()));
  q.image(std::vector<uint8_t>{'n', 'o', 't', ' ', 'a', 'n', ' ', 'i', 'm', 'a', 'g', 'e'});  // never used
  q.texture(0);
  q.texture(1);
  q.material(vec3(0.5f));                    // material 0: used, untextured
  q.material_json(emissive_textured(1));     // material 1: unused, its image is garbage
  const Scene s = q.load();
  EXPECT_TRUE(s.textures.empty());
  for (const std::string& w : s.warnings) EXPECT_EQ(w.find("images["), std::string::npos) << w;
}

TEST(TextureLoad, UndecodableImagesAreNamedInWarnings) {
  test::GltfBuilder q = emissive_quad(std::vector<uint8_t>{'G', 'I', 'F', '8', '9', 'a', 0, 0});
  const Scene s = q.load();
  EXPECT_TRUE(s.textures.empty());
  EXPECT_FALSE(s.materials[0].emissive_tex.used());
  EXPECT_TRUE(warned(s, {"images[0]", "not a PNG or JPEG"}));
  // A truncated PNG: a decoder error, still a warning and no texture.
  std::vector<uint8_t> png = test::encode_png(4, 4, 4, checker_pixels());
  png.resize(png.size() / 2);
  test::GltfBuilder t = emissive_quad(png);
  EXPECT_TRUE(t.load().textures.empty());
}

TEST(TextureLoad, ImageLimits) {
  test::GltfBuilder q = emissive_quad(test::encode_png(4, 4, 4, checker_pixels()));
  LoadOptions small;
  small.max_texture_pixels = 15;
  const Scene s = q.load(small);
  EXPECT_TRUE(s.textures.empty());
  EXPECT_TRUE(warned(s, {"exceeds the limit"}));
  LoadOptions budget;
  budget.max_texture_bytes = 63;
  EXPECT_TRUE(q.load(budget).textures.empty());
  EXPECT_EQ(q.load().textures.size(), 1u);
}

TEST(TextureLoad, JpegDecodes) {
  // A flat mid-grey JPEG survives compression closely.
  const std::vector<uint8_t> px(16 * 16 * 3, 128);
  test::GltfBuilder q = emissive_quad(test::encode_jpeg(16, 16, px), "image/jpeg");
  const Scene s = q.load();
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_NEAR(int(s.textures[0].rgba[0]), 128, 2);
}

class TextureFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("tessera_texture_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_ / "scene");
    const std::vector<uint8_t> png = test::encode_png(4, 4, 4, checker_pixels());
    for (const auto& p : {dir_ / "scene" / "tex.png", dir_ / "scene" / "my tex.png", dir_ / "outside.png"}) {
      std::ofstream f(p, std::ios::binary);
      f.write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
    }
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(TextureFiles, ImagesBesideTheSceneAreRead) {
  test::GltfBuilder q = emissive_quad_uri("tex.png");
  q.write((dir_ / "scene" / "a.gltf").string());
  const Scene s = load_gltf_file(dir_ / "scene" / "a.gltf");
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(s.textures[0].width, 4);
}

TEST_F(TextureFiles, PercentEncodedUris) {
  test::GltfBuilder q = emissive_quad_uri("my%20tex.png");
  q.write((dir_ / "scene" / "a.gltf").string());
  EXPECT_EQ(load_gltf_file(dir_ / "scene" / "a.gltf").textures.size(), 1u);
}

TEST_F(TextureFiles, UnusedImageFilesAreNeverRead) {
  // Image 0 is used; image 1 names a file that does not exist and an unused
  // material refers to it: it is never looked for, so nothing complains.
  test::GltfBuilder q = quad_scene(0);
  q.image_uri("tex.png");
  q.image_uri("missing.png");
  q.texture(0);
  q.texture(1);
  q.material_json(emissive_textured(0));
  q.material_json(emissive_textured(1));
  q.write((dir_ / "scene" / "a.gltf").string());
  const Scene s = load_gltf_file(dir_ / "scene" / "a.gltf");
  EXPECT_EQ(s.textures.size(), 1u);
  for (const std::string& w : s.warnings) EXPECT_EQ(w.find("missing.png"), std::string::npos) << w;
  // Used, it is reported as missing.
  test::GltfBuilder u = emissive_quad_uri("missing.png");
  u.write((dir_ / "scene" / "b.gltf").string());
  const Scene t = load_gltf_file(dir_ / "scene" / "b.gltf");
  EXPECT_TRUE(warned(t, {"'missing.png' no such file"}));
}

TEST_F(TextureFiles, ImagesOutsideTheSceneFolderAreNeverRead) {
  test::GltfBuilder q = emissive_quad_uri("../outside.png");
  q.write((dir_ / "scene" / "a.gltf").string());
  const Scene s = load_gltf_file(dir_ / "scene" / "a.gltf");
  EXPECT_TRUE(s.textures.empty());
  EXPECT_TRUE(warned(s, {"../outside.png"}));
}

TEST_F(TextureFiles, InMemoryScenesReadNoImageFile) {
  // The file exists and is readable, yet an inline scene naming it is refused
  // (as for any file URI in an inline scene), naming the URI.
  const std::string path = (dir_ / "scene" / "tex.png").string();
  test::GltfBuilder q = emissive_quad_uri(path);
  try {
    (void)q.load();
    FAIL() << "an inline scene read an image file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_EQ(e.kind(), InputError::Kind::Forbidden);
  }
}

}  // namespace
}  // namespace tessera
