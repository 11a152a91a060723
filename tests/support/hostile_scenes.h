#pragma once
/// Small glTF documents that ask for much memory: an accessor without a
/// bufferView declaring many (zero-filled) elements, shared by several
/// primitives, and PNGs that compress to little and decode to much.
#include "support/test_scenes.h"

#include <nlohmann/json.hpp>

#include <cstring>
#include <string>
#include <vector>

namespace tessera::test {

/// A glTF whose accessor 0 (POSITION, VEC3 float) has `count` elements and no
/// bufferView: zeros, plus a sparse triangle at vertices 0, 1, 2 so the mesh
/// has one real triangle. Mesh 0 has `primitives` primitives, all on it.
inline nlohmann::json implicit_accessor_gltf(size_t count, int primitives) {
  const uint32_t idx[3] = {0, 1, 2};
  const float val[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::vector<uint8_t> bin(sizeof idx + sizeof val);
  std::memcpy(bin.data(), idx, sizeof idx);
  std::memcpy(bin.data() + sizeof idx, val, sizeof val);
  nlohmann::json prims = nlohmann::json::array();
  for (int i = 0; i < primitives; ++i) prims.push_back({{"attributes", {{"POSITION", 0}}}});
  return {
      {"asset", {{"version", "2.0"}}},
      {"buffers", {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin.data(), bin.size())}}}},
      {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", sizeof idx}},
                       {{"buffer", 0}, {"byteOffset", sizeof idx}, {"byteLength", sizeof val}}}},
      {"accessors", {{{"componentType", 5126}, {"type", "VEC3"}, {"count", count},
                      {"sparse", {{"count", 3}, {"indices", {{"bufferView", 0}, {"componentType", 5125}}}, {"values", {{"bufferView", 1}}}}}}}},
      {"meshes", {{{"primitives", prims}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"scenes", {{{"nodes", {0}}}}},
      {"scene", 0}};
}

/// A single-colour grey PNG of `width` × `height`: a 16384 × 4096 one is ~65 KB.
inline std::vector<uint8_t> flat_png(int width, int height) {
  return encode_png(width, height, 1, std::vector<uint8_t>(size_t(width) * size_t(height), 128));
}

/// A one-triangle glTF whose material samples `copies` textures, each a
/// separate image of the same `png` bytes (base colour, emissive, normal,
/// metallic-roughness, then further materials on further triangles).
/// `tag` goes into the asset, so documents of different tags differ.
inline nlohmann::json textured_gltf(const std::vector<uint8_t>& png, int copies, const std::string& tag = {}) {
  GltfBuilder b;
  std::vector<int> tex;
  for (int i = 0; i < copies; ++i) tex.push_back(b.texture(b.image(png)));
  std::vector<PrimitiveSpec> prims;
  for (int m = 0; m * 4 < copies; ++m) {
    nlohmann::json mat = {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", tex[size_t(m * 4)]}}}}}};
    if (m * 4 + 1 < copies) mat["emissiveTexture"] = {{"index", tex[size_t(m * 4 + 1)]}};
    if (m * 4 + 2 < copies) mat["normalTexture"] = {{"index", tex[size_t(m * 4 + 2)]}};
    if (m * 4 + 3 < copies) mat["pbrMetallicRoughness"]["metallicRoughnessTexture"] = {{"index", tex[size_t(m * 4 + 3)]}};
    PrimitiveSpec p;
    const float z = float(m);
    p.positions = {vec3(0, 0, z), vec3(1, 0, z), vec3(0, 1, z)};
    p.uv0 = {vec2(0, 0), vec2(1, 0), vec2(0, 1)};
    p.material = b.material_json(mat);
    prims.push_back(p);
  }
  b.node(b.mesh(prims));
  nlohmann::json doc = b.json();
  doc["asset"]["extras"] = {{"tag", tag}};
  return doc;
}

}  // namespace tessera::test
