// The glTF loader through its public entry points, on documents written
// here: node hierarchies (matrix and TRS), primitives, index types, strips
// and fans, shared meshes, cameras, materials and warnings, and malformed or
// hostile files, which must fail with an InputError naming the field or
// file — never a crash, never a read outside the scene's folder.
#include "io/gltf_loader.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace tessera {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A glTF document assembled by hand, with one binary buffer.
class Doc {
 public:
  Doc() {
    j_ = {{"asset", {{"version", "2.0"}}}, {"scene", 0}, {"scenes", {{{"nodes", json::array()}}}},
          {"nodes", json::array()}, {"meshes", json::array()}, {"accessors", json::array()},
          {"bufferViews", json::array()}, {"materials", json::array()}};
  }

  int view(const void* data, size_t bytes) {
    while (bin_.size() % 4) bin_.push_back(0);
    const size_t off = bin_.size();
    bin_.resize(off + bytes);
    std::memcpy(bin_.data() + off, data, bytes);
    j_["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", off}, {"byteLength", bytes}});
    return int(j_["bufferViews"].size()) - 1;
  }
  int accessor(int view, int component_type, size_t count, const char* type) {
    j_["accessors"].push_back({{"bufferView", view}, {"componentType", component_type}, {"count", count}, {"type", type}});
    return int(j_["accessors"].size()) - 1;
  }
  int positions(const std::vector<vec3>& p) {
    const int a = accessor(view(p.data(), p.size() * sizeof(vec3)), 5126, p.size(), "VEC3");
    AABB b;
    for (const vec3& v : p) b.extend(v);
    j_["accessors"][a]["min"] = {b.lo.x, b.lo.y, b.lo.z};
    j_["accessors"][a]["max"] = {b.hi.x, b.hi.y, b.hi.z};
    return a;
  }
  template <typename T>
  int indices(const std::vector<T>& idx) {
    const int ct = sizeof(T) == 1 ? 5121 : sizeof(T) == 2 ? 5123 : 5125;
    return accessor(view(idx.data(), idx.size() * sizeof(T)), ct, idx.size(), "SCALAR");
  }
  static json primitive(int pos, int ind = -1, int material = -1, int mode = 4) {
    json p = {{"attributes", {{"POSITION", pos}}}, {"mode", mode}};
    if (ind >= 0) p["indices"] = ind;
    if (material >= 0) p["material"] = material;
    return p;
  }
  int mesh(const std::vector<json>& prims) {
    j_["meshes"].push_back({{"primitives", prims}});
    return int(j_["meshes"].size()) - 1;
  }
  int material(vec3 base, float metallic = 0.0f) {
    j_["materials"].push_back(
        {{"pbrMetallicRoughness", {{"baseColorFactor", {base.x, base.y, base.z, 1.0}}, {"metallicFactor", metallic}}}});
    return int(j_["materials"].size()) - 1;
  }
  int node(json n, bool root = true) {
    j_["nodes"].push_back(std::move(n));
    const int i = int(j_["nodes"].size()) - 1;
    if (root) j_["scenes"][0]["nodes"].push_back(i);
    return i;
  }
  /// One triangle mesh (0,0,0), (1,0,0), (0,1,0) with a material.
  int unit_triangle_mesh() {
    const int m = material(vec3(0.5f));
    return mesh({primitive(positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), indices(std::vector<uint32_t>{0, 1, 2}), m)});
  }

  json& j() { return j_; }
  const std::vector<uint8_t>& bin() const { return bin_; }

  /// The document with the buffer inline as a data: URI.
  [[nodiscard]] std::string inline_text() const {
    json d = j_;
    d["buffers"] = {{{"byteLength", bin_.size()},
                     {"uri", "data:application/octet-stream;base64," + test::base64(bin_.data(), bin_.size())}}};
    return d.dump();
  }
  [[nodiscard]] Scene load() const { return load_text(inline_text()); }
  static Scene load_text(const std::string& t) {
    return load_gltf_memory(std::span(reinterpret_cast<const uint8_t*>(t.data()), t.size()), "mem.gltf");
  }

 private:
  json j_;
  std::vector<uint8_t> bin_;
};

/// A fresh folder under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = fs::temp_directory_path() /
            ("tessera-gltf-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  [[nodiscard]] const fs::path& path() const { return path_; }
  void write(const fs::path& rel, const std::string& bytes) const {
    fs::create_directories((path_ / rel).parent_path());
    std::ofstream(path_ / rel, std::ios::binary) << bytes;
  }

 private:
  fs::path path_;
};

/// Runs `load` and expects an InputError of `kind` whose message contains every one of `needles`.
template <typename F>
void expect_input_error(F&& load, InputError::Kind kind, std::initializer_list<std::string> needles) {
  try {
    (void)load();
    ADD_FAILURE() << "loaded without error";
  } catch (const InputError& e) {
    EXPECT_EQ(int(e.kind()), int(kind)) << e.what();
    for (const std::string& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what() << " lacks '" << n << "'";
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
  }
}

bool has_warning(const Scene& s, const std::string& needle) {
  for (const std::string& w : s.warnings)
    if (w.find(needle) != std::string::npos) return true;
  return false;
}

std::string warnings_of(const Scene& s) {
  std::string out;
  for (const std::string& w : s.warnings) out += "\n  " + w;
  return out;
}

/// A point in the file's coordinates (a scene far from its origin is rebased around its centre).
vec3 world(const Scene& s, size_t inst, const vec3& p) {
  return vec3(dvec3(s.instances[inst].to_world * vec4(p, 1.0f)) + s.origin_in_file);
}

void expect_near(const vec3& a, const vec3& b, float tol = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

json matrix_json(const mat4& m) {
  json a = json::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) a.push_back(m[c][r]);
  return a;
}

// ---------------------------------------------------------------- structure

TEST(GltfLoader, NodeHierarchyWithTrsAndMatrix) {
  Doc d;
  const int mesh = d.unit_triangle_mesh();
  // grandchild: matrix translate (1,0,0), instancing the mesh
  const int grandchild = d.node({{"mesh", mesh}, {"matrix", matrix_json(glm::translate(mat4(1.0f), vec3(1, 0, 0)))}}, false);
  // child: TRS with a non-uniform scale after a rotation (order matters: T·R·S)
  const int child = d.node({{"children", {grandchild}},
                            {"scale", {2.0, 1.0, 1.0}},
                            {"rotation", {0.0, 0.0, std::sin(kPi / 4), std::cos(kPi / 4)}}},  // 90° about z
                           false);
  d.node({{"children", {child}}, {"translation", {10.0, 20.0, 30.0}}});
  const Scene s = d.load();
  ASSERT_EQ(s.instances.size(), 1u);
  // (1,0,0) → +grandchild (2,0,0) → scale x2 (4,0,0) → rot 90° z (0,4,0) → +T (10,24,30)
  expect_near(world(s, 0, vec3(1, 0, 0)), vec3(10, 24, 30), 1e-4f);
  // (0,1,0) → (1,1,0) → (2,1,0) → (−1,2,0) → (9,22,30)
  expect_near(world(s, 0, vec3(0, 1, 0)), vec3(9, 22, 30), 1e-4f);
  EXPECT_FALSE(s.instances[0].identity);
  // The world box holds the triangle (it is rounded outwards by an ulp).
  const double lo_z = double(s.instances[0].world_bounds.lo.z) + s.origin_in_file.z;
  EXPECT_LE(lo_z, 30.0);
  EXPECT_NEAR(lo_z, 30.0, 1e-4);
}

TEST(GltfLoader, UnnormalisedQuaternionIsNormalised) {
  Doc d;
  const int mesh = d.unit_triangle_mesh();
  d.node({{"mesh", mesh}, {"rotation", {0.0, 0.0, 2.0 * std::sin(kPi / 4), 2.0 * std::cos(kPi / 4)}}});
  const Scene s = d.load();
  expect_near(world(s, 0, vec3(1, 0, 0)), vec3(0, 1, 0));
}

TEST(GltfLoader, SeveralPrimitivesMakeOneMeshWithPerTriangleMaterials) {
  Doc d;
  const int m0 = d.material(vec3(1, 0, 0)), m1 = d.material(vec3(0, 1, 0));
  const int pa = d.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  const int pb = d.positions({{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}});
  const int mesh = d.mesh({Doc::primitive(pa, d.indices(std::vector<uint32_t>{0, 1, 2}), m0),
                           Doc::primitive(pb, d.indices(std::vector<uint32_t>{0, 1, 2, 1, 3, 2}), m1)});
  d.node({{"mesh", mesh}});
  const Scene s = d.load();
  ASSERT_EQ(s.meshes.size(), 1u);
  const Mesh& m = s.meshes[0];
  ASSERT_EQ(m.triangle_count(), 3u);
  EXPECT_EQ(m.positions.size(), 7u);
  EXPECT_EQ(s.materials[m.triangle_material[0]].base_color, vec3(1, 0, 0));
  EXPECT_EQ(s.materials[m.triangle_material[1]].base_color, vec3(0, 1, 0));
  EXPECT_EQ(s.materials[m.triangle_material[2]].base_color, vec3(0, 1, 0));
  // Second primitive's indices are rebased onto its own vertices.
  EXPECT_EQ(m.positions[m.triangles[2].y], vec3(1, 1, 1));
}

TEST(GltfLoader, IndexTypesAndNonIndexedGiveTheSameTriangles) {
  const std::vector<vec3> quad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<uint32_t> idx = {0, 1, 2, 0, 2, 3};
  std::vector<std::array<vec3, 3>> expected;
  for (size_t i = 0; i < idx.size(); i += 3) expected.push_back({quad[idx[i]], quad[idx[i + 1]], quad[idx[i + 2]]});
  for (int kind = 0; kind < 4; ++kind) {
    Doc d;
    int prim_indices = -1;
    int pos;
    if (kind == 0) prim_indices = d.indices(std::vector<uint8_t>(idx.begin(), idx.end()));
    if (kind == 1) prim_indices = d.indices(std::vector<uint16_t>(idx.begin(), idx.end()));
    if (kind == 2) prim_indices = d.indices(idx);
    if (kind == 3) {
      std::vector<vec3> flat;
      for (uint32_t i : idx) flat.push_back(quad[i]);
      pos = d.positions(flat);
    } else {
      pos = d.positions(quad);
    }
    d.node({{"mesh", d.mesh({Doc::primitive(pos, prim_indices, d.material(vec3(0.5f)))})}});
    const Scene s = d.load();
    ASSERT_EQ(s.meshes.size(), 1u) << kind;
    const Mesh& m = s.meshes[0];
    ASSERT_EQ(m.triangle_count(), 2u) << kind;
    for (size_t t = 0; t < 2; ++t) {
      EXPECT_EQ(m.positions[m.triangles[t].x], expected[t][0]) << kind;
      EXPECT_EQ(m.positions[m.triangles[t].y], expected[t][1]) << kind;
      EXPECT_EQ(m.positions[m.triangles[t].z], expected[t][2]) << kind;
    }
  }
}

TEST(GltfLoader, StripsAndFansKeepOneWinding) {
  // A strip zig-zagging along x, and a fan around the origin, all in z = 0:
  // every triangle's normal must point the same way (+z), as glTF winds them.
  const std::vector<vec3> strip = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}, {2, 0, 0}, {2, 1, 0}};
  std::vector<vec3> fan = {{0, 0, 0}};
  for (int i = 0; i < 5; ++i) fan.push_back(vec3(std::cos(0.5f * float(i)), std::sin(0.5f * float(i)), 0.0f));
  for (int mode : {5, 6}) {
    Doc d;
    const std::vector<vec3>& p = mode == 5 ? strip : fan;
    const int mat = d.material(vec3(0.5f));
    d.node({{"mesh", d.mesh({Doc::primitive(d.positions(p), -1, mat, mode)})}});
    const Scene s = d.load();
    ASSERT_EQ(s.meshes.size(), 1u);
    const Mesh& m = s.meshes[0];
    EXPECT_EQ(m.triangle_count(), p.size() - 2) << "mode " << mode;
    for (const uvec3& t : m.triangles) {
      const vec3 n = glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]);
      EXPECT_EQ(n.z > 0.0f, mode == 6) << "mode " << mode << ": winding flips inside the primitive";
      EXPECT_NE(n.z, 0.0f);
    }
  }
}

TEST(GltfLoader, SharedMeshGivesOneMeshAndManyInstances) {
  Doc d;
  const int mesh = d.unit_triangle_mesh();
  for (int i = 0; i < 20; ++i) d.node({{"mesh", mesh}, {"translation", {double(i), 0.0, 0.0}}});
  const Scene s = d.load();
  EXPECT_EQ(s.meshes.size(), 1u);
  ASSERT_EQ(s.instances.size(), 20u);
  for (size_t i = 0; i < 20; ++i) {
    EXPECT_EQ(s.instances[i].mesh, 0u);
    expect_near(world(s, i, vec3(0.0f)), vec3(float(i), 0, 0));
  }
  EXPECT_EQ(s.instanced_triangle_count(), 20u);
}

TEST(GltfLoader, PerspectiveCameraFromAChildNode) {
  Doc d;
  const int mesh = d.unit_triangle_mesh();
  d.node({{"mesh", mesh}});
  d.j()["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}}};
  const int cam = d.node({{"camera", 0}, {"rotation", {0.0, std::sin(kPi / 4), 0.0, std::cos(kPi / 4)}}}, false);  // 90° about y
  d.node({{"children", {cam}}, {"translation", {1.0, 2.0, 3.0}}, {"scale", {5.0, 5.0, 5.0}}});
  const Scene s = d.load();
  ASSERT_EQ(s.cameras.size(), 1u);
  const Camera& c = s.cameras[0];
  EXPECT_EQ(c.type, Camera::Type::Perspective);
  EXPECT_FLOAT_EQ(c.yfov, 0.5f);
  EXPECT_EQ(c.aspect_ratio, 0.0f) << "no aspectRatio in the file";
  EXPECT_EQ(c.node, cam);
  const Ray r = c.generate_ray(0.5f, 0.5f, 1.0f);
  expect_near(r.origin(), vec3(1, 2, 3));
  // Local −z rotated 90° about +y looks down −x; the parent's scale does not skew it.
  expect_near(r.direction(), vec3(-1, 0, 0));
  // Top of the image is +y.
  EXPECT_GT(c.generate_ray(0.5f, 0.0f, 1.0f).direction().y, 0.0f);
  EXPECT_FALSE(has_warning(s, "camera")) << warnings_of(s);
}

TEST(GltfLoader, OrthographicCamera) {
  Doc d;
  d.node({{"mesh", d.unit_triangle_mesh()}});
  d.j()["cameras"] = {{{"type", "orthographic"}, {"orthographic", {{"xmag", 2.0}, {"ymag", 3.0}, {"znear", 0.0}, {"zfar", 100.0}}}}};
  d.node({{"camera", 0}, {"translation", {0.0, 0.0, 10.0}}});
  const Scene s = d.load();
  ASSERT_EQ(s.cameras.size(), 1u);
  const Camera& c = s.cameras[0];
  EXPECT_EQ(c.type, Camera::Type::Orthographic);
  EXPECT_FLOAT_EQ(c.ymag, 3.0f);
  EXPECT_FLOAT_EQ(c.aspect_ratio, 2.0f / 3.0f) << "xmag / ymag";
  const Ray top = c.generate_ray(0.5f, 0.0f, 1.0f), mid = c.generate_ray(0.5f, 0.5f, 1.0f);
  expect_near(top.direction(), mid.direction());
  expect_near(top.direction(), vec3(0, 0, -1));
  expect_near(top.origin(), vec3(0, 3, 10));
  expect_near(mid.origin(), vec3(0, 0, 10));
}

// The loader keeps no camera of its own making: the render's camera choice
// (render/camera_choice.h) frames such a scene and says so in its stats.
TEST(GltfLoader, MissingCameraLeavesTheListEmptyWithoutWarning) {
  Doc d;
  d.node({{"mesh", d.unit_triangle_mesh()}});
  const Scene s = d.load();
  EXPECT_TRUE(s.cameras.empty());
  EXPECT_FALSE(has_warning(s, "camera")) << warnings_of(s);
}

TEST(GltfLoader, EveryCameraInNodeOrderWithItsAspectRatio) {
  Doc d;
  d.node({{"mesh", d.unit_triangle_mesh()}});
  d.j()["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"aspectRatio", 1.5}, {"znear", 0.1}}}},
                      {{"type", "perspective"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.1}}}}};
  // Depth first from the roots: the child of the first root comes before the second root.
  const int child = d.node({{"camera", 1}, {"translation", {0.0, 0.0, 2.0}}}, false);
  d.node({{"children", {child}}, {"translation", {1.0, 0.0, 0.0}}});
  d.node({{"camera", 0}, {"translation", {0.0, 0.0, 5.0}}});
  const Scene s = d.load();
  ASSERT_EQ(s.cameras.size(), 2u);
  EXPECT_FLOAT_EQ(s.cameras[0].yfov, 0.7f);
  EXPECT_EQ(s.cameras[0].node, child);
  expect_near(vec3(s.cameras[0].to_world[3]), vec3(1, 0, 2));
  EXPECT_EQ(s.cameras[0].aspect_ratio, 0.0f);
  EXPECT_FLOAT_EQ(s.cameras[1].yfov, 0.5f);
  EXPECT_FLOAT_EQ(s.cameras[1].aspect_ratio, 1.5f);
  expect_near(vec3(s.cameras[1].to_world[3]), vec3(0, 0, 5));
}

TEST(GltfLoader, EveryCameraIsValidatedNotOnlyTheFirst) {
  Doc d;
  d.node({{"mesh", d.unit_triangle_mesh()}});
  d.j()["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}},
                      {{"type", "perspective"}, {"perspective", {{"yfov", 4.0}, {"znear", 0.1}}}}};
  d.node({{"camera", 0}});
  d.node({{"camera", 1}});
  expect_input_error([&] { return d.load(); }, InputError::Kind::Invalid, {"cameras[1].perspective.yfov"});
}

// ---------------------------------------------------------------- materials

TEST(GltfLoader, EmissionIsFactorTimesStrength) {
  Doc d;
  const int pos = d.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  d.j()["materials"] = {{{"emissiveFactor", {1.0, 0.5, 0.25}},
                         {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 8.0}}}}},
                         {"pbrMetallicRoughness", {{"baseColorFactor", {0.2, 0.3, 0.4, 1.0}}, {"metallicFactor", 0.0}}}},
                        {{"emissiveFactor", {0.5, 0.5, 0.5}}, {"pbrMetallicRoughness", {{"metallicFactor", 0.0}}}}};
  d.j()["extensionsUsed"] = {"KHR_materials_emissive_strength"};
  d.node({{"mesh", d.mesh({Doc::primitive(pos, -1, 0), Doc::primitive(pos, -1, 1)})}});
  const Scene s = d.load();
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].emission, vec3(8.0f, 4.0f, 2.0f));
  EXPECT_EQ(s.materials[0].base_color, vec3(0.2f, 0.3f, 0.4f));
  EXPECT_EQ(s.materials[1].emission, vec3(0.5f));  // strength defaults to 1
  EXPECT_TRUE(s.warnings.empty() || !has_warning(s, "KHR_materials_emissive_strength")) << warnings_of(s);
}

TEST(GltfLoader, UnsupportedFeaturesAreWarnedByName) {
  Doc d;
  const int pos = d.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  // A 1×1 PNG as a data: URI: the loader must not decode it, only note the texture.
  const char* png =
      "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8BQDwAEhQGAhKmMIQAAAABJRU5ErkJggg==";
  d.j()["images"] = {{{"uri", png}}};
  d.j()["textures"] = {{{"source", 0}}};
  d.j()["materials"] = {
      {{"name", "textured"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0.0}}}},
      {{"name", "metal"}, {"pbrMetallicRoughness", {{"metallicFactor", 1.0}}}},
      {{"name", "iridescent"},
       {"pbrMetallicRoughness", {{"metallicFactor", 0.0}}},
       {"extensions", {{"KHR_materials_iridescence", {{"iridescenceFactor", 1.0}}}}}}};
  d.j()["extensionsUsed"] = {"KHR_materials_iridescence", "KHR_lights_punctual"};
  d.j()["extensions"] = {{"KHR_lights_punctual", {{"lights", {{{"type", "point"}, {"intensity", 10.0}}}}}}};
  d.node({{"mesh", d.mesh({Doc::primitive(pos, -1, 0), Doc::primitive(pos, -1, 1), Doc::primitive(pos, -1, 2)})}});
  d.node({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}, {"translation", {0.0, 1.0, 0.0}}});
  const Scene s = d.load();
  // Textures, metals and punctual lights are rendered: no warning for them;
  // iridescence is not, and must be named.
  EXPECT_FALSE(has_warning(s, "baseColorTexture")) << warnings_of(s);
  EXPECT_FALSE(has_warning(s, "metallicFactor")) << warnings_of(s);
  EXPECT_EQ(s.punctual_lights.size(), 1u);
  EXPECT_EQ(s.textures.size(), 1u);
  EXPECT_TRUE(has_warning(s, "KHR_materials_iridescence")) << warnings_of(s);
  // The unsupported material still renders (as Lambertian), nothing dropped.
  EXPECT_EQ(s.meshes[0].triangle_count(), 3u);
}

// Punctual lights even without extensionsUsed (an invalid but real-world file)
// are loaded and rendered.
TEST(GltfLoader, PunctualLightsWithoutExtensionsUsedAreLoaded) {
  Doc d;
  d.node({{"mesh", d.unit_triangle_mesh()}});
  d.j()["extensions"] = {{"KHR_lights_punctual", {{"lights", {{{"type", "point"}, {"intensity", 10.0}}}}}}};
  d.node({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
  const Scene s = d.load();
  EXPECT_EQ(s.punctual_lights.size(), 1u) << warnings_of(s);
}

// glTF defines the default material, so it is used without a warning.
TEST(GltfLoader, PrimitiveWithoutMaterialUsesTheDefault) {
  Doc d;
  d.node({{"mesh", d.mesh({Doc::primitive(d.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}))})}});
  const Scene s = d.load();
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "default");
  EXPECT_EQ(s.materials[0].base_color, vec3(1.0f));
  EXPECT_EQ(s.materials[0].metallic, 1.0f);
  EXPECT_EQ(s.materials[0].roughness, 1.0f);
}

TEST(GltfLoader, DegenerateTrianglesAreDroppedAndCounted) {
  Doc d;
  const int pos = d.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}});
  // One good triangle, one repeated vertex, one collinear.
  d.node({{"mesh", d.mesh({Doc::primitive(pos, d.indices(std::vector<uint16_t>{0, 1, 2, 0, 0, 1, 0, 1, 3}), d.material(vec3(0.5f)))})}});
  const Scene s = d.load();
  EXPECT_EQ(s.meshes[0].triangle_count(), 1u);
  EXPECT_EQ(s.dropped_triangles, 2u);
  EXPECT_TRUE(has_warning(s, "2 degenerate")) << warnings_of(s);
}

// ---------------------------------------------------------------- malformed

TEST(GltfLoaderMalformed, TruncatedBuffer) {
  Doc d;
  d.node({{"mesh", d.unit_triangle_mesh()}});
  json j = json::parse(d.inline_text());
  j["buffers"][0]["byteLength"] = d.bin().size() + 100;  // claims more than the data: URI holds
  expect_input_error([&] { return Doc::load_text(j.dump()); }, InputError::Kind::Malformed, {"mem.gltf"});
  // A buffer view reaching past a buffer whose declared length is right.
  json k = json::parse(d.inline_text());
  k["bufferViews"][0]["byteLength"] = d.bin().size() * 4;
  k["accessors"][0]["count"] = 3;
  try {
    (void)Doc::load_text(k.dump());
    ADD_FAILURE() << "buffer view past the buffer accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bufferView"), std::string::npos) << e.what();
  }
}

TEST(GltfLoaderMalformed, AccessorOverrunsItsBufferView) {
  Doc d;
  d.node({{"mesh", d.unit_triangle_mesh()}});
  json j = json::parse(d.inline_text());
  j["accessors"][0]["count"] = 4;  // 4 vec3 = 48 bytes in a 36-byte view
  expect_input_error([&] { return Doc::load_text(j.dump()); }, InputError::Kind::Invalid,
                     {"accessors[0]", "overruns", "bufferViews[0]"});
  json k = json::parse(d.inline_text());
  k["accessors"][0]["byteOffset"] = 4;
  expect_input_error([&] { return Doc::load_text(k.dump()); }, InputError::Kind::Invalid, {"accessors[0]", "overruns"});
  // A huge count must not overflow the size check into a small number.
  json h = json::parse(d.inline_text());
  h["accessors"][0]["count"] = 1537228672809129301ull;  // × 12 bytes wraps 64 bits
  EXPECT_THROW((void)Doc::load_text(h.dump()), InputError);
}

TEST(GltfLoaderMalformed, IndexOutOfRange) {
  Doc d;
  const int pos = d.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  d.node({{"mesh", d.mesh({Doc::primitive(pos, d.indices(std::vector<uint32_t>{0, 1, 3}), d.material(vec3(0.5f)))})}});
  expect_input_error([&] { return d.load(); }, InputError::Kind::Invalid, {"indices", "index 3", "out of range", "3 vertices"});
}

TEST(GltfLoaderMalformed, BadNodeIndex) {
  Doc d;
  d.node({{"mesh", d.unit_triangle_mesh()}});
  d.j()["scenes"][0]["nodes"].push_back(7);
  expect_input_error([&] { return d.load(); }, InputError::Kind::Invalid, {"node index 7", "out of range"});
  Doc c;
  c.node({{"mesh", c.unit_triangle_mesh()}, {"children", {5}}});
  EXPECT_THROW((void)c.load(), InputError);
  Doc m;
  m.unit_triangle_mesh();
  m.node({{"mesh", 3}});
  EXPECT_THROW((void)m.load(), InputError);
}

TEST(GltfLoaderMalformed, NodeCycle) {
  Doc d;
  const int mesh = d.unit_triangle_mesh();
  d.node({{"mesh", mesh}, {"children", {1}}});
  d.node({{"children", {0}}}, false);
  expect_input_error([&] { return d.load(); }, InputError::Kind::Invalid, {"cycle"});
  Doc s;  // a node that is its own child
  s.node({{"mesh", s.unit_triangle_mesh()}, {"children", {0}}});
  expect_input_error([&] { return s.load(); }, InputError::Kind::Invalid, {"cycle"});
}

TEST(GltfLoaderMalformed, NonFiniteTransform) {
  // JSON has no NaN or Inf literal, and 1e400 is a parse error naming the
  // number; a NaN can arise only in products (see the last case).
  Doc d;
  d.node({{"mesh", d.unit_triangle_mesh()}});
  json j = json::parse(d.inline_text());
  j["nodes"][0]["matrix"] = matrix_json(mat4(1.0f));
  std::string t = j.dump();
  const std::string one = "[1.0,0.0,0.0,0.0";
  ASSERT_NE(t.find(one), std::string::npos);
  t.replace(t.find(one), one.size(), "[1e400,0.0,0.0,0.0");
  expect_input_error([&] { return Doc::load_text(t); }, InputError::Kind::Malformed, {"mem.gltf", "1e400"});
  // Finite in double, but not in the float the renderer uses.
  Doc f;
  f.node({{"mesh", f.unit_triangle_mesh()}, {"scale", {1e39, 1.0, 1.0}}});
  expect_input_error([&] { return f.load(); }, InputError::Kind::Invalid, {"nodes[0]", "not finite"});
  // A parent scale that overflows only in the product with its child (and
  // inf·0 terms then make NaNs).
  Doc p;
  const int m = p.unit_triangle_mesh();
  const int child = p.node({{"mesh", m}, {"scale", {1e200, 1.0, 1.0}}}, false);
  p.node({{"children", {child}}, {"scale", {1e200, 1.0, 1.0}}});
  expect_input_error([&] { return p.load(); }, InputError::Kind::Invalid, {"nodes[", "not finite"});
}

TEST(GltfLoaderMalformed, NotGltfAtAll) {
  for (const std::string& t : {std::string(""), std::string("{"), std::string("[1,2]"), std::string("glTF\x02\0\0\0", 8),
                               std::string(R"({"asset":{"version":"1.0"}})")}) {
    EXPECT_THROW((void)Doc::load_text(t), InputError) << t;
  }
}

// ---------------------------------------------------------------- files and URIs

TEST(GltfLoaderFiles, FileSceneReadsItsOwnBin) {
  TempDir dir;
  Doc d;
  d.node({{"mesh", d.unit_triangle_mesh()}});
  json j = d.j();
  j["buffers"] = {{{"byteLength", d.bin().size()}, {"uri", "sub/data.bin"}}};
  dir.write("sub/data.bin", std::string(d.bin().begin(), d.bin().end()));
  dir.write("scene.gltf", j.dump());
  const Scene s = load_gltf_file(dir.path() / "scene.gltf");
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].positions[1], vec3(1, 0, 0));
}

TEST(GltfLoaderFiles, FileSceneMayNotReadOutsideItsFolder) {
  TempDir dir;
  Doc d;
  d.node({{"mesh", d.unit_triangle_mesh()}});
  // A real file one level up, to tell "refused" from "not found".
  dir.write("outside.bin", std::string(d.bin().begin(), d.bin().end()));
  for (const std::string& uri : {std::string("../../etc/hostname"), std::string("../outside.bin"),
                                 std::string("scene/../../outside.bin"), std::string("%2E%2E/outside.bin")}) {
    json j = d.j();
    j["buffers"] = {{{"byteLength", d.bin().size()}, {"uri", uri}}};
    dir.write("scene/scene.gltf", j.dump());
    expect_input_error([&] { return load_gltf_file(dir.path() / "scene" / "scene.gltf"); }, InputError::Kind::Forbidden,
                       {"refused", "scene.gltf", "only files inside the scene's folder"});
  }
  // Absolute paths are taken relative to the scene's folder (glTF URIs are
  // relative references), so they name a file that is not there: not read.
  for (const std::string& uri : {std::string("/etc/hostname"), (dir.path() / "outside.bin").string()}) {
    json j = d.j();
    j["buffers"] = {{{"byteLength", d.bin().size()}, {"uri", uri}}};
    dir.write("scene/scene.gltf", j.dump());
    try {
      (void)load_gltf_file(dir.path() / "scene" / "scene.gltf");
      ADD_FAILURE() << uri << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(uri), std::string::npos) << e.what();
    }
  }
}

TEST(GltfLoaderFiles, SymlinkOutOfTheFolderIsRefused) {
  TempDir dir;
  Doc d;
  d.node({{"mesh", d.unit_triangle_mesh()}});
  dir.write("outside.bin", std::string(d.bin().begin(), d.bin().end()));
  fs::create_directories(dir.path() / "scene");
  fs::create_symlink(dir.path() / "outside.bin", dir.path() / "scene" / "link.bin");
  json j = d.j();
  j["buffers"] = {{{"byteLength", d.bin().size()}, {"uri", "link.bin"}}};
  dir.write("scene/scene.gltf", j.dump());
  expect_input_error([&] { return load_gltf_file(dir.path() / "scene" / "scene.gltf"); }, InputError::Kind::Forbidden,
                     {"refused"});
}

TEST(GltfLoaderFiles, InMemorySceneMayNotReadAnyFile) {
  TempDir dir;
  Doc d;
  d.node({{"mesh", d.unit_triangle_mesh()}});
  dir.write("data.bin", std::string(d.bin().begin(), d.bin().end()));
  for (const std::string& uri : {(dir.path() / "data.bin").string(), std::string("data.bin"),
                                 std::string("../../etc/hostname"), std::string("file:///etc/hostname")}) {
    json j = d.j();
    j["buffers"] = {{{"byteLength", d.bin().size()}, {"uri", uri}}};
    expect_input_error([&] { return Doc::load_text(j.dump()); }, InputError::Kind::Forbidden, {"refused", "data: URIs"});
  }
  // An image URI is a file read too.
  json j = json::parse(d.inline_text());
  j["images"] = {{{"uri", (dir.path() / "data.bin").string()}}};
  j["textures"] = {{{"source", 0}}};
  j["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  expect_input_error([&] { return Doc::load_text(j.dump()); }, InputError::Kind::Forbidden, {"refused"});
}

TEST(GltfLoaderFiles, MissingFilesNameThemselves) {
  expect_input_error([] { return load_gltf_file("/nonexistent/dir/scene.gltf"); }, InputError::Kind::NotFound,
                     {"/nonexistent/dir/scene.gltf"});
  TempDir dir;
  Doc d;
  d.node({{"mesh", d.unit_triangle_mesh()}});
  json j = d.j();
  j["buffers"] = {{{"byteLength", d.bin().size()}, {"uri", "missing.bin"}}};
  dir.write("scene.gltf", j.dump());
  expect_input_error([&] { return load_gltf_file(dir.path() / "scene.gltf"); }, InputError::Kind::Malformed,
                     {"scene.gltf", "missing.bin"});
}

TEST(GltfLoaderFiles, BinaryGlbFromMemory) {
  Doc d;
  d.node({{"mesh", d.unit_triangle_mesh()}});
  json j = d.j();
  j["buffers"] = {{{"byteLength", d.bin().size()}}};
  std::string js = j.dump();
  while (js.size() % 4) js += ' ';
  std::vector<uint8_t> bin = d.bin();
  while (bin.size() % 4) bin.push_back(0);
  std::string glb;
  auto u32 = [&](uint32_t v) { glb.append(reinterpret_cast<const char*>(&v), 4); };
  glb = "glTF";
  u32(2);
  u32(uint32_t(12 + 8 + js.size() + 8 + bin.size()));
  u32(uint32_t(js.size()));
  u32(0x4E4F534Au);  // JSON
  glb += js;
  u32(uint32_t(bin.size()));
  u32(0x004E4942u);  // BIN
  glb.append(reinterpret_cast<const char*>(bin.data()), bin.size());
  const Scene s = load_gltf_memory(std::span(reinterpret_cast<const uint8_t*>(glb.data()), glb.size()), "mem.glb");
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].positions[2], vec3(0, 1, 0));
}

TEST(GltfLoaderFiles, BundledScenesLoadWithoutErrors) {
  const Scene s = load_gltf_file(test::source_path("scenes/cornell-bunny.gltf"));
  EXPECT_EQ(s.instances.size(), 7u);
  EXPECT_EQ(s.cameras.size(), 1u);
  uint64_t tris = 0;
  for (const Mesh& m : s.meshes) tris += m.triangle_count();
  EXPECT_EQ(tris + s.dropped_triangles, 69451u + 12u);
  bool light = false;
  for (const Material& m : s.materials) light |= m.emission == vec3(17.0f, 12.0f, 4.0f);
  EXPECT_TRUE(light) << "the light's emission is (17, 12, 4) per scenes/refs/README.md";
}

}  // namespace
}  // namespace tessera
