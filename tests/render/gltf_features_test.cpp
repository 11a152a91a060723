// The glTF features past plain triangle meshes (gltf_loader_test's ground),
// each in a small file written by the test: vertex attributes, sparse
// accessors, byte strides, materials and their extensions, alpha masking,
// emission, scenes, cameras, GLB, the feature set and render paths; and
// malformed variants giving clear errors, and unsupported features named in
// warnings.
#include "render/render_variants.h"
#include "scheduler/render_scene.h"
#include "support/small_render.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <cstring>
#include <iostream>

namespace tessera {
namespace {

using nlohmann::json;

Scene load_json(const json& doc, const LoadOptions& opt = {}) {
  const std::string t = doc.dump();
  return load_gltf_memory(std::span(reinterpret_cast<const uint8_t*>(t.data()), t.size()), "test.gltf", opt);
}

bool has_warning(const Scene& s, const std::string& part) {
  for (const std::string& w : s.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

/// Expects loading to throw an InputError whose message contains `part`.
template <typename Fn>
void expect_input_error(Fn&& load, const std::string& part) {
  try {
    (void)load();
    ADD_FAILURE() << "no error; expected one mentioning '" << part << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}


const std::vector<vec3> kQuad = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
const std::vector<uint32_t> kQuadIdx = {0, 1, 2, 0, 2, 3};
const std::vector<vec2> kQuadUv = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};

/// A primitive of the quad [-1,1]² at height z facing +z.
test::PrimitiveSpec quad(int material, float z = 0.0f, float half = 1.0f) {
  test::PrimitiveSpec p;
  for (const vec3& v : kQuad) p.positions.push_back(vec3(v.x * half, v.y * half, z));
  p.indices = kQuadIdx;
  p.uv0 = kQuadUv;
  p.material = material;
  return p;
}

/// Orthographic camera looking down −z from z = 5 over [-1,1]².
void top_camera(test::GltfBuilder& b) { b.orthographic_camera(glm::translate(mat4(1.0f), vec3(0, 0, 5)), 1, 1); }

json lambert(vec3 c) {
  return {{"pbrMetallicRoughness", {{"baseColorFactor", {c.x, c.y, c.z, 1}}, {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}}};
}

// ---------------------------------------------------------------- geometry

TEST(Normals, ShadeWithTheInterpolatedNormal) {
  // A flat quad whose vertex normals lean 60° away: under light from straight
  // above it shades as cos 60° = ½ of the flat quad.
  for (bool with_normals : {false, true}) {
    test::GltfBuilder b;
    test::PrimitiveSpec p = quad(b.material(vec3(0.5f)));
    if (with_normals) p.normals.assign(4, vec3(std::sin(kPi / 3), 0.0f, std::cos(kPi / 3)));
    b.node(b.mesh({p}));
    top_camera(b);
    b.light({{"type", "directional"}, {"intensity", 2.0}});
    const Scene s = b.load();
    EXPECT_EQ(s.meshes[0].has_normals(), with_normals);
    const RenderResult r = test::render_square(s, 8, 1);
    const double expected = 0.5 / kPi * 2.0 * (with_normals ? 0.5 : 1.0);
    for (const FilmPixel& px : r.film.pixels()) ASSERT_NEAR(px.mean(0), expected, 1e-4 * expected);
    EXPECT_EQ(r.stats.variant.find("smooth") != std::string::npos || r.stats.variant.find("pbr") != std::string::npos,
              with_normals);
  }
}

TEST(Normals, ZeroLengthAndInwardNormalsNeverMisshade) {
  for (vec3 n : {vec3(0.0f), vec3(0.0f, 0.0f, -1.0f), vec3(std::nanf(""), 0.0f, 1.0f)}) {
    test::GltfBuilder b;
    test::PrimitiveSpec p = quad(b.material(vec3(0.5f)));
    p.normals.assign(4, n);
    b.node(b.mesh({p}));
    top_camera(b);
    b.light({{"type", "directional"}, {"intensity", 2.0}});
    const RenderResult r = test::render_square(b.load(), 8, 1);
    EXPECT_EQ(r.stats.counters.nonfinite_samples, 0u);
    // Zero and NaN fall back to the face normal; an inward normal is turned to the front face.
    for (const FilmPixel& px : r.film.pixels()) ASSERT_NEAR(px.mean(0), 0.5 / kPi * 2.0, 1e-4);
  }
}

TEST(Normals, MixedPrimitivesKeepArraysAligned) {
  test::GltfBuilder b;
  const int m = b.material(vec3(0.5f));
  test::PrimitiveSpec a = quad(m), c = quad(m, 1.0f);
  c.normals.assign(4, vec3(0, 0, 1));
  b.node(b.mesh({a, c, quad(m, 2.0f)}));
  const Scene s = b.load();
  const Mesh& mesh = s.meshes[0];
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  EXPECT_EQ(mesh.normals[0], vec3(0.0f));  // first primitive: none (flat)
  EXPECT_EQ(mesh.normals[4], vec3(0, 0, 1));
  EXPECT_EQ(mesh.normals[8], vec3(0.0f));
  EXPECT_EQ(mesh.uv[0].size(), mesh.positions.size());
  EXPECT_TRUE(mesh.colors.empty());
}

TEST(VertexColours, MultiplyTheBaseColour) {
  test::GltfBuilder b;
  test::PrimitiveSpec p = quad(b.material(vec3(1.0f, 0.5f, 1.0f)));
  p.colors.assign(4, vec4(1.0f, 1.0f, 0.0f, 1.0f));
  b.node(b.mesh({p}));
  top_camera(b);
  b.light({{"type", "directional"}, {"intensity", kPi}});
  const RenderResult r = test::render_square(b.load(), 4, 1);
  EXPECT_NE(std::find(r.stats.features_used.begin(), r.stats.features_used.end(),
                      "vertex colours: COLOR_0 multiplies the base colour"),
            r.stats.features_used.end());
  for (const FilmPixel& px : r.film.pixels()) {
    ASSERT_NEAR(px.mean(0), 1.0, 1e-5);
    ASSERT_NEAR(px.mean(1), 0.5, 1e-5);
    ASSERT_EQ(px.mean(2), 0.0);
  }
}

TEST(TexCoords, SecondSetIsUsedWhenTheMaterialSaysSo) {
  test::GltfBuilder b;
  std::vector<uint8_t> px = {255, 255, 255, 255, 0, 0, 0, 255};  // 2×1: white | black
  b.image(test::encode_png(2, 1, 4, px));
  b.texture(0, b.sampler(33071, 33071, 9728));
  json m = lambert(vec3(0.0f));
  m["emissiveFactor"] = {1, 1, 1};
  m["emissiveTexture"] = {{"index", 0}, {"texCoord", 1}};
  test::PrimitiveSpec p = quad(b.material_json(m));
  p.uv0.assign(4, vec2(0.75f, 0.5f));  // would be black everywhere
  p.uv1.assign(4, vec2(0.25f, 0.5f));  // white everywhere
  b.node(b.mesh({p}));
  top_camera(b);
  const RenderResult r = test::render_square(b.load(), 4, 0);
  for (const FilmPixel& f : r.film.pixels()) ASSERT_NEAR(f.mean(0), 1.0, 1e-6);
}

/// A hand-made document: one triangle whose POSITION accessor is `pos`,
/// over a buffer holding `bin`.
json triangle_doc(const std::vector<uint8_t>& bin, const json& views, const json& pos) {
  return {{"asset", {{"version", "2.0"}}},
          {"scenes", {{{"nodes", {0}}}}},
          {"nodes", {{{"mesh", 0}}}},
          {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
          {"accessors", {pos}},
          {"bufferViews", views},
          {"buffers", {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + test::base64(bin.data(), bin.size())}}}}};
}

template <typename T>
void put(std::vector<uint8_t>& bin, const std::vector<T>& v) {
  const size_t off = bin.size();
  bin.resize(off + v.size() * sizeof(T));
  std::memcpy(bin.data() + off, v.data(), v.size() * sizeof(T));
}

TEST(SparseAccessors, SubstituteValuesOverTheBase) {
  std::vector<uint8_t> bin;
  put(bin, std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});  // base: 36 bytes
  put(bin, std::vector<uint16_t>{2, 0});                    // sparse index 2 (+ padding)
  put(bin, std::vector<float>{0, 2, 0});                    // its new value
  const json views = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
                      {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 2}},
                      {{"buffer", 0}, {"byteOffset", 40}, {"byteLength", 12}}};
  json pos = {{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"},
              {"sparse", {{"count", 1}, {"indices", {{"bufferView", 1}, {"componentType", 5123}}}, {"values", {{"bufferView", 2}}}}}};
  const Scene s = load_json(triangle_doc(bin, views, pos));
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].positions[2], vec3(0, 2, 0));
  EXPECT_EQ(s.meshes[0].positions[1], vec3(1, 0, 0));
  // Without a bufferView the base is all zeros.
  json zero = pos;
  zero.erase("bufferView");
  zero["sparse"]["count"] = 1;
  const Scene z = load_json(triangle_doc(bin, views, zero));
  EXPECT_EQ(z.dropped_triangles, 1u);  // (0,0,0) twice: degenerate, dropped
  // Malformed: an index out of range, and indices not increasing.
  std::vector<uint8_t> bad = bin;
  const uint16_t five = 5;
  std::memcpy(bad.data() + 36, &five, 2);
  expect_input_error([&] { return load_json(triangle_doc(bad, views, pos)); }, "sparse.indices");
  json twice = pos;
  twice["sparse"]["count"] = 2;
  std::vector<uint8_t> b2;
  put(b2, std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});
  put(b2, std::vector<uint16_t>{2, 1});
  put(b2, std::vector<float>{0, 2, 0, 2, 0, 0});
  const json views2 = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
                       {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 4}},
                       {{"buffer", 0}, {"byteOffset", 40}, {"byteLength", 24}}};
  expect_input_error([&] { return load_json(triangle_doc(b2, views2, twice)); }, "strictly increasing");
}

TEST(ByteStride, InterleavedAttributesAreRead) {
  // POSITION and NORMAL interleaved in one view with a 24-byte stride.
  std::vector<uint8_t> bin;
  put(bin, std::vector<float>{0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1});
  json doc = triangle_doc(bin, {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 72}, {"byteStride", 24}}},
                          {{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}});
  doc["accessors"].push_back({{"bufferView", 0}, {"byteOffset", 12}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}});
  doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 1;
  const Scene s = load_json(doc);
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].positions[1], vec3(1, 0, 0));
  EXPECT_EQ(s.meshes[0].positions[2], vec3(0, 1, 0));
  EXPECT_EQ(s.meshes[0].normals[2], vec3(0, 0, 1));
  // A stride smaller than the element is an error naming it.
  doc["bufferViews"][0]["byteStride"] = 8;
  expect_input_error([&] { return load_json(doc); }, "byteStride");
}

TEST(Attributes, CountMismatchIsAnError) {
  test::GltfBuilder b;
  test::PrimitiveSpec p = quad(b.material(vec3(0.5f)));
  p.normals.assign(3, vec3(0, 0, 1));
  b.node(b.mesh({p}));
  expect_input_error([&] { return b.load(); }, "NORMAL: has 3 elements for 4 vertices");
}

TEST(Primitives, PointsAndLinesAreIgnoredWithAWarning) {
  test::GltfBuilder b;
  test::PrimitiveSpec lines = quad(b.material(vec3(0.5f)));
  lines.mode = 1;
  b.node(b.mesh({lines, quad(0, 1.0f)}));
  const Scene s = b.load();
  EXPECT_TRUE(has_warning(s, "primitive mode 1 (points or lines) ignored"));
  EXPECT_EQ(s.meshes[0].triangle_count(), 2u);
}

// ---------------------------------------------------------------- materials

TEST(Materials, LambertConventionAndFullMetallicRoughness) {
  test::GltfBuilder b;
  b.material(vec3(0.5f));                                                  // metallic 0, roughness 1
  b.material_json({{"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 0.5}}}});
  b.material_json({{"pbrMetallicRoughness", {{"metallicFactor", 1.0}}}});  // glTF defaults otherwise
  b.material_json({{"pbrMetallicRoughness", {{"metallicFactor", 0.0}}},
                   {"extensions",
                    {{"KHR_materials_ior", {{"ior", 1.33}}},
                     {"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
                     {"KHR_materials_volume", {{"thicknessFactor", 0.1}}}}}});
  std::vector<test::PrimitiveSpec> prims;
  for (int i = 0; i < 4; ++i) prims.push_back(quad(i, float(i)));
  prims.push_back(quad(-1, 5.0f));  // no material: glTF's default
  b.node(b.mesh(prims));
  const Scene s = b.load();
  ASSERT_EQ(s.materials.size(), 5u);
  EXPECT_TRUE(s.materials[0].lambert);
  EXPECT_FALSE(s.materials[1].lambert);
  EXPECT_FLOAT_EQ(s.materials[1].roughness, 0.5f);
  EXPECT_FALSE(s.materials[2].lambert);
  EXPECT_FLOAT_EQ(s.materials[2].metallic, 1.0f);
  EXPECT_FLOAT_EQ(s.materials[3].ior, 1.33f);
  EXPECT_FLOAT_EQ(s.materials[3].transmission, 1.0f);
  EXPECT_FALSE(s.materials[3].thin_walled);
  EXPECT_EQ(s.materials[4].name, "default");
  EXPECT_FLOAT_EQ(s.materials[4].metallic, 1.0f);
  const RenderResult r = test::render_square(s, 4, 1);
  EXPECT_NE(r.stats.variant.find("pbr"), std::string::npos);
}

TEST(Materials, SmoothMetalMirrorsWithItsBaseColour) {
  // A mirror (metallic 1, roughness 0) facing the camera reflects the emitter
  // behind the camera: at normal incidence Schlick's F is the base colour.
  test::GltfBuilder b;
  const int mirror = b.material_json(
      {{"pbrMetallicRoughness", {{"baseColorFactor", {0.9, 0.5, 0.2, 1}}, {"metallicFactor", 1.0}, {"roughnessFactor", 0.0}}}});
  const int light = b.material(vec3(0.0f), vec3(2.0f));
  test::PrimitiveSpec e = quad(light, 2.0f, 4.0f);
  std::swap(e.indices[1], e.indices[2]);  // faces down
  std::swap(e.indices[4], e.indices[5]);
  b.node(b.mesh({quad(mirror), e}));
  b.orthographic_camera(glm::translate(mat4(1.0f), vec3(0, 0, 1)), 1, 1);
  const RenderResult r = test::render_square(b.load(), 8, 1);
  for (const FilmPixel& px : r.film.pixels()) {
    ASSERT_NEAR(px.mean(0), 1.8, 1e-4);
    ASSERT_NEAR(px.mean(1), 1.0, 1e-4);
    ASSERT_NEAR(px.mean(2), 0.4, 1e-4);
  }
}

TEST(Materials, SmoothThinGlassTransmitsOneMinusFresnel) {
  // A thin-walled glass sheet (ior 1.5) in front of an emitter of radiance 1:
  // at normal incidence it transmits 1 − ((1.5 − 1)/(1.5 + 1))² = 0.96.
  test::GltfBuilder b;
  const int glass = b.material_json({{"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 0.0}}},
                                     {"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}}}}});
  const int light = b.material(vec3(0.0f), vec3(1.0f));
  b.node(b.mesh({quad(glass, 0.0f), quad(light, -1.0f, 4.0f)}));
  top_camera(b);
  b.use_extension("KHR_materials_transmission");
  const RenderResult r = test::render_square(b.load(), 16, 2, 8);
  const test::FilmMean m = test::film_mean(r.film);
  EXPECT_NEAR(m.mean[0], 0.96, 4.0 * m.stderr_[0] + 1e-4);
  EXPECT_GT(m.stderr_[0], 0.0);  // reflection or transmission is chosen per sample
}

TEST(Materials, WhiteRoughDielectricFurnaceConservesEnergy) {
  // The furnace box with white rough plastic walls (metallic 0, roughness 0.5):
  // specular and diffuse together reflect all light, so the image is
  // Le·(d + 1) as for white Lambert; rough white metal loses energy instead.
  auto furnace = [](const json& mat) {
    test::GltfBuilder b = test::furnace_box(vec3(1.0f), vec3(0.5f));
    json doc = b.json();
    json m = mat;
    m["emissiveFactor"] = doc["materials"][0]["emissiveFactor"];
    m["extensions"] = doc["materials"][0]["extensions"];
    doc["materials"][0] = m;
    return load_json(doc);
  };
  const int depth = 3;
  const test::FilmMean plastic = test::film_mean(test::render_square(
      furnace({{"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 1}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.5}}}}),
      16, depth, 4).film);
  EXPECT_NEAR(plastic.mean[0] / (0.5 * (depth + 1)), 1.0, 0.02);
  const test::FilmMean metal = test::film_mean(test::render_square(
      furnace({{"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 1}}, {"metallicFactor", 1.0}, {"roughnessFactor", 1.0}}}}),
      16, depth, 4).film);
  EXPECT_LT(metal.mean[0], 0.5 * (depth + 1) * 0.9);  // single scattering loses energy, never gains
  EXPECT_GT(metal.mean[0], 0.5);
}

TEST(Materials, UnsupportedPropertiesAreNamedInWarnings) {
  test::GltfBuilder b;
  b.image(test::encode_png(1, 1, 4, {255, 255, 255, 255}));
  b.texture(0);
  b.material_json({{"pbrMetallicRoughness", {{"metallicFactor", 0.0}}},
                   {"occlusionTexture", {{"index", 0}}},
                   {"extensions",
                    {{"KHR_materials_iridescence", {{"iridescenceFactor", 1.0}}},
                     {"KHR_materials_volume", {{"thicknessFactor", 1.0}, {"attenuationDistance", 2.0}}},
                     {"KHR_materials_transmission", {{"transmissionFactor", 0.5}, {"transmissionTexture", {{"index", 0}}}}}}}});
  b.material_json({{"alphaMode", "BLEND"}});
  b.node(b.mesh({quad(0), quad(1, 1.0f)}));
  b.use_extension("KHR_materials_iridescence", true);
  const Scene s = b.load();
  EXPECT_TRUE(has_warning(s, "occlusionTexture ignored"));
  EXPECT_TRUE(has_warning(s, "'KHR_materials_iridescence' not supported"));
  EXPECT_TRUE(has_warning(s, "extensionsRequired names 'KHR_materials_iridescence'"));
  EXPECT_TRUE(has_warning(s, "attenuation ignored"));
  EXPECT_TRUE(has_warning(s, "transmissionTexture ignored"));
  EXPECT_TRUE(has_warning(s, "alphaMode BLEND rendered as MASK"));
}

TEST(Materials, ClearcoatSheenAndSpecularFactorsAreReadAndTheirTexturesNamed) {
  test::GltfBuilder b;
  b.image(test::encode_png(1, 1, 4, {255, 255, 255, 255}));
  b.texture(0);
  b.material_json({{"pbrMetallicRoughness", {{"metallicFactor", 0.0}}},
                   {"extensions",
                    {{"KHR_materials_clearcoat", {{"clearcoatFactor", 0.7}, {"clearcoatRoughnessFactor", 0.2},
                                                  {"clearcoatNormalTexture", {{"index", 0}}}}},
                     {"KHR_materials_sheen", {{"sheenColorFactor", {0.5, 0.4, 0.3}}, {"sheenRoughnessFactor", 0.6}}},
                     {"KHR_materials_specular", {{"specularFactor", 0.5}, {"specularColorFactor", {1.0, 0.5, 2.0}},
                                                 {"specularTexture", {{"index", 0}}}}}}}});
  b.material_json({{"pbrMetallicRoughness", {{"metallicFactor", 0.0}}},
                   {"extensions", {{"KHR_materials_specular", {{"specularFactor", 0.0}}}}}});
  b.node(b.mesh({quad(0), quad(1, 1.0f)}));
  b.use_extension("KHR_materials_clearcoat", true);
  const Scene s = b.load();
  const Material& m = s.materials[0];
  EXPECT_FLOAT_EQ(m.clearcoat, 0.7f);
  EXPECT_FLOAT_EQ(m.clearcoat_roughness, 0.2f);
  EXPECT_EQ(m.sheen_color, vec3(0.5f, 0.4f, 0.3f));
  EXPECT_FLOAT_EQ(m.sheen_roughness, 0.6f);
  EXPECT_FLOAT_EQ(m.specular, 0.5f);
  EXPECT_EQ(m.specular_color, vec3(1.0f, 0.5f, 2.0f));
  EXPECT_TRUE(m.layered());
  EXPECT_FALSE(m.lambert);
  EXPECT_FALSE(s.materials[1].layered());
  EXPECT_FALSE(s.materials[1].lambert);  // specular 0: no longer the convention's Lambertian
  EXPECT_FALSE(has_warning(s, "not supported")) << s.warnings.size();
  EXPECT_FALSE(has_warning(s, "extensionsRequired"));
  EXPECT_TRUE(has_warning(s, "clearcoatNormalTexture ignored"));
  EXPECT_TRUE(has_warning(s, "specularTexture ignored"));
  // Clearcoat and sheen are compiled into the full variant only.
  EXPECT_EQ(test::render_square(s, 8, 2).stats.variant, "full");
}

TEST(Materials, MalformedValuesAreErrorsNamingTheField) {
  auto with = [](const json& m) {
    test::GltfBuilder b;
    b.material_json(m);
    b.node(b.mesh({quad(0)}));
    return b;
  };
  expect_input_error([&] { return with({{"alphaMode", "SOMETIMES"}}).load(); }, "alphaMode");
  expect_input_error([&] { return with({{"extensions", {{"KHR_materials_ior", {{"ior", 0.5}}}}}}).load(); }, "KHR_materials_ior.ior");
  expect_input_error([&] { return with({{"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 2.0}}}}}}).load(); },
                     "transmissionFactor");
  expect_input_error([&] { return with({{"emissiveTexture", {{"index", 7}}}}).load(); }, "emissiveTexture.index");
  expect_input_error([&] { return with({{"extensions", {{"KHR_materials_clearcoat", {{"clearcoatFactor", 1.5}}}}}}).load(); },
                     "KHR_materials_clearcoat.clearcoatFactor");
  expect_input_error(
      [&] { return with({{"extensions", {{"KHR_materials_sheen", {{"sheenColorFactor", {0.5, -1, 0}}}}}}}).load(); },
      "KHR_materials_sheen.sheenColorFactor[1]");
  expect_input_error([&] { return with({{"extensions", {{"KHR_materials_specular", {{"specularColorFactor", 3}}}}}}).load(); },
                     "KHR_materials_specular.specularColorFactor");
  test::GltfBuilder t = with({{"emissiveTexture", {{"index", 0}}}, {"emissiveFactor", {1, 1, 1}}});
  t.image(test::encode_png(1, 1, 4, {255, 255, 255, 255}));
  t.texture(0, 3);  // sampler 3 does not exist
  expect_input_error([&] { return t.load(); }, "sampler index 3 out of range");
  test::GltfBuilder x = with(
      {{"emissiveTexture", {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"offset", {1, 2, 3}}}}}}}}, {"emissiveFactor", {1, 1, 1}}});
  x.image(test::encode_png(1, 1, 4, {255, 255, 255, 255}));
  x.texture(0);
  expect_input_error([&] { return x.load(); }, "KHR_texture_transform.offset");
}

TEST(Textures, UnsupportedSourcesAndUvSetsAreWarned) {
  test::GltfBuilder b;
  b.material_json({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}, {"texCoord", 2}}}}},
                   {"emissiveTexture", {{"index", 1}}},
                   {"emissiveFactor", {1, 1, 1}}});
  b.image(test::encode_png(1, 1, 4, {255, 255, 255, 255}));
  b.texture(0);
  b.node(b.mesh({quad(0)}));
  json doc = b.json();
  doc["textures"].push_back({{"extensions", {{"KHR_texture_basisu", {{"source", 0}}}}}});
  doc["samplers"] = {{{"minFilter", 9987}}};
  doc["textures"][0]["sampler"] = 0;
  doc["materials"][0]["occlusionTexture"] = {{"index", 0}, {"texCoord", 0}};
  doc["materials"][0]["normalTexture"] = {{"index", 0}};
  const Scene s = load_json(doc);
  EXPECT_TRUE(has_warning(s, "mipmapped minification not supported"));
  EXPECT_TRUE(has_warning(s, "TEXCOORD_2 not supported"));
  EXPECT_TRUE(has_warning(s, "KHR_texture_basisu"));
  EXPECT_EQ(s.textures.size(), 1u);  // the normal map's image, decoded once
}

TEST(NormalMaps, TangentSpaceFromUvsOrTangents) {
  // One normal-map texel tilting the normal 60° along the tangent (red) or
  // the bitangent (green, image-up); a light tilted 60° towards +x. Computed
  // tangents follow ∂p/∂u = +x and the bitangent −∂p/∂v = +y on this quad,
  // so a red tilt faces the light (cos 0) and a green tilt does not (cos²60°).
  // A TANGENT attribute of +y turns the red tilt towards +y instead.
  const float s60 = std::sin(kPi / 3), c60 = std::cos(kPi / 3);
  auto code = [](float v) { return uint8_t(std::lround((v * 0.5f + 0.5f) * 255.0f)); };
  struct Case {
    vec3 nt;
    bool tangent_y;
  };
  const vec3 light(s60, 0.0f, c60);
  for (const Case& k : {Case{vec3(s60, 0, c60), false}, Case{vec3(0, s60, c60), false}, Case{vec3(s60, 0, c60), true},
                        Case{vec3(0, 0, 1), false}}) {
    // The expected cosine from the 8-bit texel as stored: (T, B, N) = (x, y, z)
    // from the UVs, or (y, −x, z) from TANGENT +y (B = N × T).
    const vec3 q = glm::normalize(vec3(code(k.nt.x), code(k.nt.y), code(k.nt.z)) * (2.0f / 255.0f) - vec3(1.0f));
    const vec3 t = k.tangent_y ? vec3(0, 1, 0) : vec3(1, 0, 0), bt = k.tangent_y ? vec3(-1, 0, 0) : vec3(0, 1, 0);
    const double cos = glm::dot(glm::normalize(q.x * t + q.y * bt + q.z * vec3(0, 0, 1)), light);
    EXPECT_NEAR(cos, k.nt.x > 0.5f && !k.tangent_y ? 1.0 : (k.nt.z > 0.99f ? c60 : c60 * c60), 0.01);
    test::GltfBuilder b;
    b.image(test::encode_png(1, 1, 3, {code(k.nt.x), code(k.nt.y), code(k.nt.z)}));
    b.texture(0);
    json m = lambert(vec3(0.5f));
    m["normalTexture"] = {{"index", 0}};
    test::PrimitiveSpec p = quad(b.material_json(m));
    p.normals.assign(4, vec3(0, 0, 1));
    if (k.tangent_y) p.tangents.assign(4, vec4(0, 1, 0, 1));
    b.node(b.mesh({p}));
    top_camera(b);
    // Light travels along −(sin60, 0, cos60): the node's −z turned 60° about +y.
    b.light({{"type", "directional"}, {"intensity", 2.0}}, glm::rotate(mat4(1.0f), kPi / 3, vec3(0, 1, 0)));
    const Scene sc = b.load();
    ASSERT_NEAR(sc.punctual_lights[0].direction.x, -s60, 1e-5f);
    const RenderResult r = test::render_square(sc, 4, 1);
    EXPECT_TRUE(std::any_of(r.stats.features_used.begin(), r.stats.features_used.end(),
                            [](const std::string& f) { return f.rfind("normal maps:", 0) == 0; }));
    const double expected = 0.5 / kPi * 2.0 * cos;
    for (const FilmPixel& px : r.film.pixels())
      ASSERT_NEAR(px.mean(0), expected, 0.01 * expected) << "normal " << k.nt.x << "," << k.nt.y << " tangent_y " << k.tangent_y;
  }
}

// ---------------------------------------------------------------- alpha

/// 4×4 alpha checker: even cells opaque, odd cells transparent.
std::vector<uint8_t> alpha_checker() {
  std::vector<uint8_t> px;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) px.insert(px.end(), {0, 0, 0, uint8_t((x + y) % 2 ? 0 : 255)});
  return px;
}

TEST(AlphaMask, HitsAndShadowsPassThroughMaskedTexels) {
  // A black alpha-checkered sheet above a white plane lit from straight
  // above: through a hole the camera sees the plane lit through the same hole.
  test::GltfBuilder b;
  b.image(test::encode_png(4, 4, 4, alpha_checker()));
  b.texture(0, b.sampler(10497, 10497, 9728));
  json m = lambert(vec3(1.0f));
  m["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  m["alphaMode"] = "MASK";
  const int sheet = b.material_json(m);
  const int white = b.material(vec3(1.0f));
  b.node(b.mesh({quad(sheet, 1.0f)}));
  b.node(b.mesh({quad(white, 0.0f, 2.0f)}));
  top_camera(b);
  b.light({{"type", "directional"}, {"intensity", kPi}});
  const Scene s = b.load();
  EXPECT_TRUE(s.meshes[0].alpha_masked);
  EXPECT_FALSE(s.meshes[1].alpha_masked);
  // Every accel layout applies the mask in closest- and any-hit queries
  // (the wide ones per accepted packet lane).
  for (AccelType accel : {AccelType::Bvh2, AccelType::Bvh4, AccelType::Bvh8}) {
    const RenderResult r = test::render_square(s, 16, 1, 1, "auto", accel);
    EXPECT_TRUE(std::any_of(r.stats.features_used.begin(), r.stats.features_used.end(),
                            [](const std::string& f) { return f.rfind("alpha masking:", 0) == 0; }));
    EXPECT_EQ(r.stats.variant, "full");  // masked with a punctual light
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) {
        const bool hole = (x / 4 + y / 4) % 2 == 1;
        ASSERT_NEAR(r.film.at(x, y).mean(0), hole ? 1.0 : 0.0, 1e-5)
            << accel_type_name(accel) << " " << x << "," << y;
      }
  }
}

TEST(AlphaMask, ConstantAlphaNeedsNoTest) {
  test::GltfBuilder b;
  json below = lambert(vec3(1.0f)), above = lambert(vec3(1.0f));
  below["pbrMetallicRoughness"]["baseColorFactor"] = {1, 1, 1, 0.2};
  below["alphaMode"] = "MASK";
  above["pbrMetallicRoughness"]["baseColorFactor"] = {1, 1, 1, 0.8};
  above["alphaMode"] = "MASK";
  b.node(b.mesh({quad(b.material_json(below))}));
  b.node(b.mesh({quad(b.material_json(above), 1.0f)}));
  const Scene s = b.load();
  ASSERT_EQ(s.meshes.size(), 1u);  // the invisible one is gone entirely
  EXPECT_FALSE(s.meshes[0].alpha_masked);
}

TEST(AlphaMask, VertexAlphaIsTested) {
  test::GltfBuilder b;
  json m = lambert(vec3(1.0f));
  m["alphaMode"] = "MASK";
  test::PrimitiveSpec p = quad(b.material_json(m));
  p.colors = {vec4(1, 1, 1, 0), vec4(1, 1, 1, 1), vec4(1, 1, 1, 1), vec4(1, 1, 1, 0)};
  b.node(b.mesh({p}));
  EXPECT_TRUE(b.load().meshes[0].alpha_masked);
}

// ---------------------------------------------------------------- emission

TEST(Emission, DoubleSidedEmittersShineFromBothFaces) {
  for (bool two_sided : {false, true}) {
    test::GltfBuilder b;
    json m = lambert(vec3(0.0f));
    m["emissiveFactor"] = {1, 1, 1};
    m["doubleSided"] = two_sided;
    test::PrimitiveSpec p = quad(b.material_json(m));
    std::swap(p.indices[1], p.indices[2]);  // faces away from the camera
    std::swap(p.indices[4], p.indices[5]);
    b.node(b.mesh({p}));
    top_camera(b);
    const RenderResult r = test::render_square(b.load(), 4, 0);
    for (const FilmPixel& px : r.film.pixels()) ASSERT_EQ(px.mean(0), two_sided ? 1.0 : 0.0);
  }
}

TEST(Emission, TexturedEmittersLightLikeTheirMeanTexel) {
  // A ceiling light textured with a constant sRGB 128 lights the floor as an
  // untextured light of factor srgb(128) does: NEE evaluates the texture.
  auto scene = [](bool textured) {
    test::GltfBuilder b;
    json m = lambert(vec3(0.0f));
    if (textured) {
      b.image(test::encode_png(2, 2, 3, std::vector<uint8_t>(12, 128)));
      b.texture(0);
      m["emissiveFactor"] = {1, 1, 1};
      m["emissiveTexture"] = {{"index", 0}};
    } else {
      m["emissiveFactor"] = {kSrgbToLinear[128], kSrgbToLinear[128], kSrgbToLinear[128]};
    }
    test::PrimitiveSpec l = quad(b.material_json(m), 1.0f, 0.5f);
    std::swap(l.indices[1], l.indices[2]);
    std::swap(l.indices[4], l.indices[5]);
    b.node(b.mesh({l, quad(b.material(vec3(0.8f)), 0.0f, 2.0f)}));
    b.orthographic_camera(glm::translate(mat4(1.0f), vec3(0, 0, 0.5f)), 1, 1);
    return b.load();
  };
  const test::FilmMean a = test::film_mean(test::render_square(scene(true), 16, 2, 4).film);
  const test::FilmMean u = test::film_mean(test::render_square(scene(false), 16, 2, 4).film);
  EXPECT_GT(u.mean[0], 0.0);
  EXPECT_NEAR(a.mean[0], u.mean[0], 4.0 * std::hypot(a.stderr_[0], u.stderr_[0]) + 1e-6);
}

// ---------------------------------------------------------------- scenes, cameras, GLB

TEST(Scenes, SceneIndexPicksOneAndTheOthersAreNeverConverted) {
  test::GltfBuilder b;
  const int m = b.material(vec3(0.5f));
  const int n0 = b.node(b.mesh({quad(m)}));
  const int n1 = b.node(b.mesh({quad(m), quad(m, 1.0f)}));
  b.scene({n1});
  (void)n0;
  LoadOptions opt;
  opt.scene_index = 1;
  const Scene s = b.load(opt);
  ASSERT_EQ(s.meshes.size(), 1u);  // only the chosen scene's mesh
  EXPECT_EQ(s.meshes[0].triangle_count(), 4u);
  opt.scene_index = 2;
  expect_input_error([&] { return b.load(opt); }, "scene index 2 out of range");
}

TEST(Cameras, AnyNodeInTheHierarchy) {
  test::GltfBuilder b;
  b.node(b.mesh({quad(b.material(vec3(0.5f)))}));
  json doc = b.json();
  doc["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}}};
  doc["nodes"].push_back({{"translation", {1, 2, 3}}, {"children", {2}}});
  doc["nodes"].push_back({{"translation", {0, 0, 4}}, {"camera", 0}});
  doc["scenes"][0]["nodes"] = {0, 1};
  const Scene s = load_json(doc);
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(vec3(s.cameras[0].to_world[3]), vec3(1, 2, 7));
  EXPECT_FLOAT_EQ(s.cameras[0].yfov, 0.5f);
}

TEST(Glb, BinaryContainerWithEmbeddedImage) {
  test::GltfBuilder b;
  b.image(test::encode_png(4, 4, 4, alpha_checker()), "image/png", test::ImageStore::BufferView);
  b.texture(0);
  json m = lambert(vec3(1.0f));
  m["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  b.node(b.mesh({quad(b.material_json(m))}));
  const std::vector<uint8_t> glb = b.glb();
  const Scene s = load_gltf_memory(glb, "test.glb");
  EXPECT_EQ(s.meshes.size(), 1u);
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(s.textures[0].rgba[3], 255);
  EXPECT_EQ(s.textures[0].rgba[7], 0);
}

TEST(Nodes, SkinsAndMorphTargetsAreNamedInWarnings) {
  test::GltfBuilder b;
  b.node(b.mesh({quad(b.material(vec3(0.5f)))}));
  json doc = b.json();
  doc["nodes"][0]["skin"] = 0;
  doc["skins"] = {{{"joints", {0}}}};
  doc["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", 0}}};
  const Scene s = load_json(doc);
  EXPECT_TRUE(has_warning(s, "skin ignored"));
  EXPECT_TRUE(has_warning(s, "morph targets ignored"));
}

// ---------------------------------------------------------------- lights (loading)

TEST(Lights, PlacedByTheirNodes) {
  test::GltfBuilder b;
  b.node(b.mesh({quad(b.material(vec3(0.5f)))}));
  const mat4 m = glm::translate(mat4(1.0f), vec3(1, 2, 3)) * glm::rotate(mat4(1.0f), kPi / 2, vec3(0, 1, 0)) *
                 glm::scale(mat4(1.0f), vec3(5.0f));
  b.light({{"type", "spot"}, {"intensity", 2.0}, {"color", {1, 0.5, 0}}, {"spot", {{"outerConeAngle", 0.5}}}}, m);
  const Scene s = b.load();
  ASSERT_EQ(s.punctual_lights.size(), 1u);
  const PunctualLight& l = s.punctual_lights[0];
  EXPECT_EQ(l.type, PunctualLight::Type::Spot);
  EXPECT_NEAR(glm::distance(l.position, vec3(1, 2, 3)), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::distance(l.direction, vec3(-1, 0, 0)), 0.0f, 1e-5f);  // −z turned about +y; scale ignored
  EXPECT_EQ(l.intensity, vec3(2.0f, 1.0f, 0.0f));
}

TEST(Lights, MalformedLightsAreErrorsNamingTheField) {
  auto with = [](const json& light, int index = 0) {
    test::GltfBuilder b;
    b.node(b.mesh({quad(b.material(vec3(0.5f)))}));
    b.light(light);
    json doc = b.json();
    doc["nodes"][1]["extensions"]["KHR_lights_punctual"]["light"] = index;
    return doc;
  };
  expect_input_error([&] { return load_json(with({{"type", "point"}}, 3)); }, "light index 3 out of range");
  expect_input_error([&] { return load_json(with({{"type", "laser"}})); }, "lights[0].type");
  expect_input_error(
      [&] { return load_json(with({{"type", "spot"}, {"spot", {{"innerConeAngle", 0.6}, {"outerConeAngle", 0.5}}}})); },
      "lights[0].spot");
  expect_input_error([&] { return load_json(with({{"type", "point"}, {"intensity", -1.0}})); }, "lights[0].intensity");
  expect_input_error([&] { return load_json(with({{"type", "point"}, {"color", {1, 1}}})); }, "lights[0].color");
}

// ---------------------------------------------------------------- features and render paths

TEST(Features, DefaultSceneRunsTheCheapestPathAndListsWhatItLeavesOut) {
  const Scene s = load_gltf_file(test::source_path("scenes/cornell-bunny.gltf"));
  const RenderResult r = test::render_square(s, 8, 2);
  EXPECT_EQ(r.stats.variant, "lambert");
  const auto& out = r.stats.features_left_out;
  for (const char* f : {"textures:", "vertex normals:", "specular lobes:", "punctual lights:", "alpha masking:"})
    EXPECT_TRUE(std::any_of(out.begin(), out.end(), [&](const std::string& x) { return x.rfind(f, 0) == 0; })) << f;
  const auto has = [](const std::vector<std::string>& list, const char* f) {
    return std::any_of(list.begin(), list.end(), [&](const std::string& x) { return x.rfind(f, 0) == 0; });
  };
  EXPECT_TRUE(has(r.stats.features_used, "area lights:"));
  EXPECT_TRUE(has(r.stats.features_used, "accel:"));
  // tlas "auto": the cost model's choice for this layout, listed where it went.
  EXPECT_TRUE(has(r.stats.accel.tlas_used ? r.stats.features_used : r.stats.features_left_out, "tlas:"));
  const json j = r.stats.to_json();
  EXPECT_TRUE(j.contains("features_used") && j.contains("features_left_out") && j.contains("texture_bytes"));
}

/// A small lit scene that needs exactly the features in `bits`: a floor
/// under a sheet and an emissive box, with vertex normals and colours,
/// GGX, textures, an alpha mask, a clearcoat, a point light and an
/// environment added as the bits ask. The environment goes into `cfg`.
Scene scene_needing(FeatureSet bits, RenderConfig& cfg) {
  test::GltfBuilder b;
  const bool textured = bits & (feat::kTextures | feat::kAlphaMask);
  if (textured) {
    std::vector<uint8_t> px;  // 4×4 colour checker; odd cells transparent
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x)
        px.insert(px.end(), {uint8_t(60 + 40 * x), uint8_t(200 - 30 * y), 120, uint8_t((x + y) % 2 ? 0 : 255)});
    b.image(test::encode_png(4, 4, 4, px));
    b.texture(0, b.sampler(10497, 10497, 9728));
  }
  json floor = lambert(vec3(0.7f, 0.6f, 0.5f));
  if (bits & feat::kSpecular) {
    floor["pbrMetallicRoughness"]["metallicFactor"] = 0.4;
    floor["pbrMetallicRoughness"]["roughnessFactor"] = 0.35;
  }
  if (bits & feat::kTextures) floor["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  if (bits & feat::kLayers) floor["extensions"]["KHR_materials_clearcoat"] = {{"clearcoatFactor", 0.6}};
  json sheet = lambert(vec3(0.3f, 0.5f, 0.8f));
  if (bits & feat::kAlphaMask) {
    sheet["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    sheet["alphaMode"] = "MASK";
  }
  test::PrimitiveSpec f = quad(b.material_json(floor), 0.0f, 2.0f);
  if (bits & feat::kShadingNormals) {
    f.normals = {normalize(vec3(-0.3f, -0.3f, 1)), normalize(vec3(0.3f, -0.3f, 1)), normalize(vec3(0.3f, 0.3f, 1)),
                 normalize(vec3(-0.3f, 0.3f, 1))};
    f.colors = {vec4(1, 0.5f, 0.5f, 1), vec4(0.5f, 1, 0.5f, 1), vec4(0.5f, 0.5f, 1, 1), vec4(1, 1, 1, 1)};
  }
  b.node(b.mesh({f}));
  b.node(b.mesh({quad(b.material_json(sheet), 0.6f, 0.5f)}));
  b.node(test::box_mesh(b, vec3(-0.4f, -0.4f, 1.4f), vec3(0.4f, 0.4f, 1.6f), b.material(vec3(0.0f), vec3(4.0f))));
  if (bits & feat::kDeltaLights)
    b.light({{"type", "point"}, {"intensity", 3.0}}, glm::translate(mat4(1.0f), vec3(0.8f, -0.6f, 1.0f)));
  b.perspective_camera(glm::inverse(glm::lookAt(vec3(0.5f, -2.5f, 3.0f), vec3(0.0f), vec3(0, 0, 1))), 0.9f);
  if (bits & feat::kEnvironment) cfg.set("environment", json::array({0.3, 0.4, 0.5}));
  return b.load();
}

/// How far `a` is from `ref`, pixel by pixel: pixels off by more than 1e-5
/// relative (in any channel), and the mean absolute difference over the
/// mean value.
struct PixelDiff {
  int pixels_off = 0;
  double mean_rel = 0.0;
};
PixelDiff pixel_diff(const std::vector<float>& a, const std::vector<float>& ref) {
  PixelDiff d;
  double sum_diff = 0.0, sum_ref = 0.0;
  for (size_t p = 0; p + 2 < ref.size(); p += 3) {
    bool off = false;
    for (size_t c = p; c < p + 3; ++c) {
      const double e = std::abs(double(a[c]) - double(ref[c]));
      sum_diff += e;
      sum_ref += std::abs(double(ref[c]));
      off |= e > 1e-5 * (std::abs(double(ref[c])) + 1e-3);
    }
    d.pixels_off += off;
  }
  d.mean_rel = sum_diff / sum_ref;
  return d;
}

TEST(Features, EveryVariantRendersTheFullPathsImage) {
  // Each variant is the full path with features compiled out, so on a scene
  // that needs no more than it has, the image is the full path's, pixel for
  // pixel; a few pixels may take another branch on a last-bit float
  // difference (3 of 576 on cornell-bunny).
  constexpr int kSize = 24;
  for (size_t v = 0; v < kFullVariant; ++v) {
    const char* name = kRenderVariants[v].name;
    RenderConfig cfg;
    cfg.width = cfg.height = kSize;
    cfg.spp = {2, 2};
    cfg.max_depth = 4;
    cfg.threads = 2;
    const Scene s = scene_needing(kRenderVariants[v].features, cfg);
    ArenaPool pool;
    const RenderResult a = render_scene(pool, s, cfg);
    ASSERT_EQ(a.stats.variant, name) << "the scene must select the variant under test";
    cfg.variant = "full";
    const RenderResult f = render_scene(pool, s, cfg);
    ASSERT_EQ(f.stats.variant, "full");
    const std::vector<float> ra = a.film.rgb(), rf = f.film.rgb();
    ASSERT_GT(test::film_mean(f.film).mean.x, 1e-3) << name << ": a black image would compare equal vacuously";
    const PixelDiff d = pixel_diff(ra, rf);
    std::cout << "[ figure   ] " << name << ": " << d.pixels_off << " of " << kSize * kSize
              << " pixels off, mean relative difference " << d.mean_rel << std::endl;
    EXPECT_LE(d.pixels_off, 6) << name;
    EXPECT_LT(d.mean_rel, 1e-5) << name;
    // The comparison itself tells a 0.1% brighter image apart.
    std::vector<float> brighter = rf;
    for (float& x : brighter) x *= 1.001f;
    EXPECT_GT(pixel_diff(brighter, rf).mean_rel, 1e-5);
  }
}

TEST(Features, TheVariantKeyAndItsOldNameRunTheSameVariantAndStatsNameItTwice) {
  const Scene s = load_gltf_file(test::source_path("scenes/cornell-bunny.gltf"));
  for (const char* key : {"variant", "render_path"}) {
    RenderConfig cfg;
    cfg.width = cfg.height = 8;
    cfg.max_depth = 2;
    cfg.set(key, "full");
    ArenaPool pool;
    const RenderResult r = render_scene(pool, s, cfg);
    EXPECT_EQ(r.stats.variant, "full") << key;
    const json j = r.stats.to_json();
    EXPECT_EQ(j.value("variant", ""), "full") << key;
    EXPECT_EQ(j.value("render_path", ""), "full") << key << ": the old name, for one release";
  }
  const RenderResult a = test::render_square(s, 8, 2);  // "auto": the cheapest covering variant
  EXPECT_EQ(a.stats.to_json().value("variant", ""), a.stats.variant);
  EXPECT_EQ(a.stats.to_json().value("render_path", ""), a.stats.variant);
}

TEST(Features, APathThatLacksAFeatureIsRefused) {
  test::GltfBuilder b;
  b.node(b.mesh({quad(b.material_json({{"pbrMetallicRoughness", {{"metallicFactor", 1.0}}}}))}));
  expect_input_error([&] { return test::render_square(b.load(), 4, 1, 1, "lambert"); },
                     "lacks what the scene needs: specular lobes");
  RenderConfig cfg;
  expect_input_error([&] { cfg.set("render_path", "fastest"); return 0; }, "config.render_path");
}

}  // namespace
}  // namespace tessera
