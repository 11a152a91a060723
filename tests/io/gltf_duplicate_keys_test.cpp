// A glTF whose JSON names a key twice is refused naming the key's path:
// tinygltf would silently keep the last value. The same holds for the JSON
// chunk of a GLB, for files and for scenes in memory, and for a number no
// double holds.
#include "io/gltf_loader.h"
#include "support/temp_dir.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <fstream>

namespace tessera {
namespace {

test::GltfBuilder one_triangle() {
  test::GltfBuilder b;
  b.node(b.mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2}, b.material(vec3(0.5f))));
  return b;
}

/// `text` with its first `from` replaced by `to` (the test's own corruption).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

uint32_t le32(const std::vector<uint8_t>& b, size_t at) {
  return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 | uint32_t(b[at + 3]) << 24;
}

/// The GLB's JSON chunk, and the GLB with `json` as its JSON chunk instead.
std::string glb_json(const std::vector<uint8_t>& glb) {
  return {reinterpret_cast<const char*>(glb.data()) + 20, le32(glb, 12)};
}
std::vector<uint8_t> with_json(const std::vector<uint8_t>& glb, std::string json) {
  while (json.size() % 4) json += ' ';
  const std::vector<uint8_t> rest(glb.begin() + 20 + le32(glb, 12), glb.end());
  std::vector<uint8_t> out;
  auto u32 = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
  };
  u32(0x46546C67);  // "glTF"
  u32(2);
  u32(uint32_t(20 + json.size() + rest.size()));
  u32(uint32_t(json.size()));
  u32(0x4E4F534A);  // "JSON"
  out.insert(out.end(), json.begin(), json.end());
  out.insert(out.end(), rest.begin(), rest.end());
  return out;
}

std::string refusal(const std::vector<uint8_t>& bytes, const std::string& name) {
  try {
    (void)load_gltf_memory(bytes, name);
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputError::Kind::Malformed) << e.what();
    EXPECT_EQ(e.field(), name);
    return e.what();
  }
  ADD_FAILURE() << name << " loaded";
  return {};
}

std::vector<uint8_t> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

TEST(GltfDuplicateKeys, AKeyNamedTwiceIsRefusedNamingItsPath) {
  const std::string text = one_triangle().text();
  ASSERT_NO_THROW((void)load_gltf_memory(bytes_of(text), "scene.gltf"));
  const std::string twice = replaced(text, R"("mesh":0)", R"("mesh":0,"mesh":0)");
  EXPECT_EQ(refusal(bytes_of(twice), "scene.gltf"),
            "scene.gltf: duplicate key \"nodes[0].mesh\" (an object must name each key once)");
  const std::string top = replaced(text, R"("asset":)", R"("scene":0,"asset":)");
  EXPECT_NE(refusal(bytes_of(top), "scene.gltf").find("duplicate key \"scene\""), std::string::npos);
}

TEST(GltfDuplicateKeys, TheJsonChunkOfAGlbIsChecked) {
  const std::vector<uint8_t> glb = one_triangle().glb();
  ASSERT_NO_THROW((void)load_gltf_memory(glb, "scene.glb"));
  const std::string json = glb_json(glb);
  const std::vector<uint8_t> twice = with_json(glb, replaced(json, R"("mesh":0)", R"("mesh":0,"mesh":0)"));
  ASSERT_NO_THROW((void)load_gltf_memory(with_json(glb, json), "same.glb")) << "the test's GLB rebuild is sound";
  EXPECT_NE(refusal(twice, "scene.glb").find("duplicate key \"nodes[0].mesh\""), std::string::npos);
}

TEST(GltfDuplicateKeys, AFileSceneIsCheckedToo) {
  test::TempDir dir;
  std::ofstream(dir / "scene.gltf") << replaced(one_triangle().text(), R"("mesh":0)", R"("mesh":0,"mesh":0)");
  try {
    (void)load_gltf_file(dir / "scene.gltf");
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("duplicate key \"nodes[0].mesh\""), std::string::npos) << e.what();
  }
}

TEST(GltfDuplicateKeys, ANumberNoDoubleHoldsIsNamed) {
  const std::string text = replaced(one_triangle().text(), R"("mesh":0)", R"("mesh":0,"extras":{"big":1e400})");
  EXPECT_NE(refusal(bytes_of(text), "scene.gltf").find("number 1e400 out of range at \"nodes[0].extras.big\""),
            std::string::npos);
}

}  // namespace
}  // namespace tessera
