// The loader's memory budget (LoadOptions::max_scene_bytes) and node limit:
// declared sizes are charged before they are allocated, a huge accessor
// without a bufferView is refused naming it, an accessor shared by several
// primitives of a mesh is read once, images are charged by their headers
// (and a check decodes none), and the node limit names the node.
#include "io/gltf_loader.h"
#include "io/scene_budget.h"
#include "support/hostile_scenes.h"

#include <gtest/gtest.h>

#include <string>

namespace tessera {
namespace {

using nlohmann::json;

std::span<const uint8_t> bytes_of(const std::string& s) { return {reinterpret_cast<const uint8_t*>(s.data()), s.size()}; }

Scene load_doc(const json& doc, const LoadOptions& opt) {
  const std::string text = doc.dump();
  return load_gltf_memory(bytes_of(text), "doc", opt);
}

SceneCost check_doc(const json& doc, const LoadOptions& opt) {
  const std::string text = doc.dump();
  return check_gltf_memory(bytes_of(text), "doc", opt);
}

/// The OverBudgetError message of loading `doc` under `opt`, "" when it loads.
std::string over_budget(const json& doc, const LoadOptions& opt) {
  try {
    (void)load_doc(doc, opt);
  } catch (const OverBudgetError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneBudget, HugeImplicitAccessorIsRefusedNamingItBeforeAllocating) {
  // 64 M zero-filled VEC3 elements: 768 MiB as floats, as much again as vertices.
  LoadOptions opt;
  opt.max_scene_bytes = 256ull << 20;
  const std::string msg = over_budget(test::implicit_accessor_gltf(size_t(1) << 26, 1), opt);
  EXPECT_NE(msg.find("accessors[0]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("67108864 elements"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::to_string(256ull << 20)), std::string::npos) << msg;
  EXPECT_EQ(over_budget(test::implicit_accessor_gltf(size_t(1) << 26, 8), opt), msg) << "the same accessor crosses it first";
}

TEST(SceneBudget, AccessorSharedByPrimitivesIsReadOnce) {
  const size_t n = size_t(1) << 16;
  const Scene one = load_doc(test::implicit_accessor_gltf(n, 1), {});
  const Scene eight = load_doc(test::implicit_accessor_gltf(n, 8), {});
  ASSERT_EQ(one.meshes.size(), 1u);
  ASSERT_EQ(eight.meshes.size(), 1u);
  EXPECT_EQ(one.meshes[0].positions.size(), n);
  EXPECT_EQ(eight.meshes[0].positions.size(), n) << "eight primitives on one accessor share its vertices";
  EXPECT_EQ(eight.meshes[0].triangle_count(), 8u) << "each primitive keeps its own triangles";
  // Charged once too: the vertices once, each primitive's triangles apart.
  const uint64_t c1 = check_doc(test::implicit_accessor_gltf(n, 1), {}).bytes;
  const uint64_t c8 = check_doc(test::implicit_accessor_gltf(n, 8), {}).bytes;
  const uint64_t vertices = n * (16 + 12), per_primitive = n * (4 + 16);
  EXPECT_GE(c1, vertices + per_primitive);
  EXPECT_LT(c8, 2 * vertices + 8 * per_primitive) << c8;
}

TEST(SceneBudget, WithinTheBudgetTheSceneLoadsAndTheCheckSaysItsCost) {
  const size_t n = size_t(1) << 16;
  const json doc = test::implicit_accessor_gltf(n, 8);
  const uint64_t cost = check_doc(doc, {}).bytes;
  LoadOptions opt;
  opt.max_scene_bytes = cost;
  EXPECT_EQ(load_doc(doc, opt).meshes.size(), 1u);
  opt.max_scene_bytes = cost - 1;
  EXPECT_NE(over_budget(doc, opt), "");
}

TEST(SceneBudget, ImagesAreChargedByTheirHeaderAndACheckDecodesNone) {
  const std::vector<uint8_t> png = test::flat_png(2048, 1024);  // a few KB, 8 MiB as RGBA
  const json doc = test::textured_gltf(png, 1);
  const uint64_t cost = check_doc(doc, {}).bytes;
  EXPECT_GE(cost, 2048ull * 1024 * (4 + 1)) << "RGBA kept and the grey channel read";
  LoadOptions opt;
  opt.max_scene_bytes = 4ull << 20;
  const std::string msg = over_budget(doc, opt);
  EXPECT_NE(msg.find("images[0]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("2048x1024"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::to_string(4ull << 20)), std::string::npos) << msg;
  opt.max_scene_bytes = cost;
  const Scene s = load_doc(doc, opt);
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(s.textures[0].rgba.size(), 2048u * 1024u * 4u);
}

TEST(SceneBudget, NodeLimitNamesTheNode) {
  test::GltfBuilder b;
  const int mesh = b.mesh({vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)}, {0, 1, 2}, b.material(vec3(0.5f)));
  for (int i = 0; i < 11; ++i) b.node(mesh);
  LoadOptions opt;
  opt.max_nodes = 11;
  EXPECT_EQ(b.load(opt).instances.size(), 11u);
  opt.max_nodes = 10;
  try {
    (void)b.load(opt);
    FAIL() << "11 nodes loaded under a limit of 10";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("nodes[10]"), std::string::npos) << msg;
    EXPECT_NE(msg.find("10 nodes"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace tessera
