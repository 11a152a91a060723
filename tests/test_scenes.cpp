#include "test_scenes.h"

#include <cstring>

namespace tessera::test {

std::string source_path(const std::string& rel) { return std::string(TESSERA_SOURCE_DIR) + "/" + rel; }

std::string base64(const void* data, size_t size) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const uint8_t*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (size_t i = 0; i < size; i += 3) {
    const uint32_t b0 = p[i], b1 = i + 1 < size ? p[i + 1] : 0, b2 = i + 2 < size ? p[i + 2] : 0;
    const uint32_t v = (b0 << 16) | (b1 << 8) | b2;
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < size ? k[(v >> 6) & 63] : '=';
    out += i + 2 < size ? k[v & 63] : '=';
  }
  return out;
}

int GltfBuilder::material(vec3 base_color, vec3 emission, const std::string& name) {
  nlohmann::json m = {{"pbrMetallicRoughness",
                       {{"baseColorFactor", {base_color.x, base_color.y, base_color.z, 1.0}},
                        {"metallicFactor", 0.0},
                        {"roughnessFactor", 1.0}}}};
  if (!name.empty()) m["name"] = name;
  if (emission != vec3(0.0f)) {
    const float s = std::max(1.0f, max_component(emission));
    m["emissiveFactor"] = {emission.x / s, emission.y / s, emission.z / s};
    m["extensions"] = {{"KHR_materials_emissive_strength", {{"emissiveStrength", s}}}};
  }
  materials_.push_back(m);
  return int(materials_.size()) - 1;
}

int GltfBuilder::mesh(const std::vector<vec3>& positions, const std::vector<uint32_t>& indices, int material) {
  meshes_.push_back({positions, indices, material});
  return int(meshes_.size()) - 1;
}

int GltfBuilder::node(int mesh, const mat4& m, const std::string& name) {
  nlohmann::json n = {{"mesh", mesh}};
  if (m != mat4(1.0f)) {
    std::vector<float> v(16);
    std::memcpy(v.data(), glm::value_ptr(m), sizeof(float) * 16);
    n["matrix"] = v;
  }
  if (!name.empty()) n["name"] = name;
  nodes_.push_back(n);
  return int(nodes_.size()) - 1;
}

void GltfBuilder::perspective_camera(const mat4& m, float yfov) {
  cameras_.push_back({{"type", "perspective"}, {"perspective", {{"yfov", yfov}, {"znear", 0.01}}}});
  std::vector<float> v(16);
  std::memcpy(v.data(), glm::value_ptr(m), sizeof(float) * 16);
  nodes_.push_back({{"camera", int(cameras_.size()) - 1}, {"matrix", v}});
}

void GltfBuilder::orthographic_camera(const mat4& m, float xmag, float ymag) {
  cameras_.push_back({{"type", "orthographic"},
                      {"orthographic", {{"xmag", xmag}, {"ymag", ymag}, {"znear", 0.0}, {"zfar", 1e6}}}});
  std::vector<float> v(16);
  std::memcpy(v.data(), glm::value_ptr(m), sizeof(float) * 16);
  nodes_.push_back({{"camera", int(cameras_.size()) - 1}, {"matrix", v}});
}

nlohmann::json GltfBuilder::json() const {
  using nlohmann::json;
  std::vector<uint8_t> bin;
  json accessors = json::array(), views = json::array(), meshes = json::array();
  auto append = [&](const void* data, size_t bytes) {
    while (bin.size() % 4) bin.push_back(0);
    const size_t off = bin.size();
    bin.resize(off + bytes);
    std::memcpy(bin.data() + off, data, bytes);
    views.push_back({{"buffer", 0}, {"byteOffset", off}, {"byteLength", bytes}});
    return int(views.size()) - 1;
  };
  for (const MeshData& m : meshes_) {
    AABB b;
    for (const vec3& p : m.positions) b.extend(p);
    const int pv = append(m.positions.data(), m.positions.size() * sizeof(vec3));
    accessors.push_back({{"bufferView", pv},
                         {"componentType", 5126},
                         {"count", m.positions.size()},
                         {"type", "VEC3"},
                         {"min", {b.lo.x, b.lo.y, b.lo.z}},
                         {"max", {b.hi.x, b.hi.y, b.hi.z}}});
    const int pa = int(accessors.size()) - 1;
    const int iv = append(m.indices.data(), m.indices.size() * sizeof(uint32_t));
    accessors.push_back({{"bufferView", iv}, {"componentType", 5125}, {"count", m.indices.size()}, {"type", "SCALAR"}});
    const int ia = int(accessors.size()) - 1;
    json prim = {{"attributes", {{"POSITION", pa}}}, {"indices", ia}, {"mode", 4}};
    if (m.material >= 0) prim["material"] = m.material;
    meshes.push_back({{"primitives", json::array({prim})}});
  }
  json scene_nodes = json::array();
  for (size_t i = 0; i < nodes_.size(); ++i) scene_nodes.push_back(i);
  json doc = {{"asset", {{"version", "2.0"}}},
              {"scene", 0},
              {"scenes", json::array({{{"nodes", scene_nodes}}})},
              {"nodes", nodes_},
              {"meshes", meshes},
              {"materials", materials_},
              {"accessors", accessors},
              {"bufferViews", views},
              {"buffers", json::array({{{"byteLength", bin.size()},
                                        {"uri", "data:application/octet-stream;base64," + base64(bin.data(), bin.size())}}})},
              {"extensionsUsed", json::array({"KHR_materials_emissive_strength"})}};
  if (!cameras_.empty()) doc["cameras"] = cameras_;
  return doc;
}

Scene GltfBuilder::load(const LoadOptions& opt) const {
  const std::string t = text();
  return load_gltf_memory(std::span(reinterpret_cast<const uint8_t*>(t.data()), t.size()), "test.gltf", opt);
}

GltfBuilder furnace_box(vec3 albedo, vec3 emission) {
  GltfBuilder b;
  const int m = b.material(albedo, emission, "wall");
  // 8 corners; 12 triangles wound so their front faces point into the box.
  const std::vector<vec3> p = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                               {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  const std::vector<uint32_t> idx = {
      0, 1, 2, 0, 2, 3,  // z = -1, normal +z
      4, 7, 6, 4, 6, 5,  // z = +1, normal -z
      0, 4, 5, 0, 5, 1,  // y = -1, normal +y
      3, 2, 6, 3, 6, 7,  // y = +1, normal -y
      0, 3, 7, 0, 7, 4,  // x = -1, normal +x
      1, 5, 6, 1, 6, 2,  // x = +1, normal -x
  };
  b.node(b.mesh(p, idx, m));
  b.perspective_camera(mat4(1.0f), 1.0f);
  return b;
}

}  // namespace tessera::test
