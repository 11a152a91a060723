#include "lab/stability_scenes.h"

#include "core/pcg32.h"

#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace tessera::stability {
namespace {

std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot read");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string s = ss.str();
  return {s.begin(), s.end()};
}

void put_u32(std::vector<uint8_t>& out, uint32_t v) {
  const size_t at = out.size();
  out.resize(at + 4);
  std::memcpy(out.data() + at, &v, 4);
}

}  // namespace

Mesh icosphere(int subdivisions, float radius, vec3 center) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<dvec3> v = {{-1, t, 0}, {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                          {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<uvec3> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                          {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                          {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (dvec3& p : v) p = glm::normalize(p);
  for (int s = 0; s < subdivisions; ++s) {
    // One midpoint per edge, shared by both triangles of that edge.
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto [it, fresh] = mid.try_emplace({key.first, key.second}, uint32_t(v.size()));
      if (fresh) v.push_back(glm::normalize(v[a] + v[b]));
      return it->second;
    };
    std::vector<uvec3> next;
    next.reserve(f.size() * 4);
    for (const uvec3& tri : f) {
      const uint32_t ab = midpoint(tri.x, tri.y), bc = midpoint(tri.y, tri.z), ca = midpoint(tri.z, tri.x);
      next.insert(next.end(), {{tri.x, ab, ca}, {tri.y, bc, ab}, {tri.z, ca, bc}, {ab, bc, ca}});
    }
    f = std::move(next);
  }
  Mesh m;
  m.name = "icosphere";
  m.positions.reserve(v.size());
  for (const dvec3& p : v) m.positions.push_back(vec3(dvec3(center) + double(radius) * p));
  m.triangles = std::move(f);
  m.triangle_material.assign(m.triangles.size(), 0);
  return m;
}

Mesh height_grid(int n, float step, vec3 origin, float amplitude, uint64_t seed) {
  Mesh m;
  m.name = "grid";
  Pcg32 rng;
  rng.seed(seed, 7);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.positions.push_back(origin + vec3(float(i) * step, float(j) * step, amplitude * (2.0f * rng.next_float() - 1.0f)));
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
      // Alternate the diagonal so both orientations of shared diagonals occur.
      if ((i + j) % 2 == 0) {
        m.triangles.emplace_back(a, b, d);
        m.triangles.emplace_back(a, d, c);
      } else {
        m.triangles.emplace_back(a, b, c);
        m.triangles.emplace_back(b, d, c);
      }
    }
  }
  m.triangle_material.assign(m.triangles.size(), 0);
  return m;
}

Scene scene_of(std::vector<Mesh> meshes, vec3 albedo, vec3 emission) {
  Scene s;
  Material mat;
  mat.name = "stability";
  mat.base_color = albedo;
  mat.emission = emission;
  s.materials.push_back(mat);
  for (Mesh& m : meshes) {
    m.triangle_material.assign(m.triangles.size(), 0);
    s.meshes.push_back(std::move(m));
    s.add_instance(uint32_t(s.meshes.size() - 1), mat4(1.0f), s.meshes.back().name);
  }
  s.cameras.push_back(Camera{});
  return s;
}

Scene furnace_box(float albedo, float emission) {
  Mesh m;
  m.name = "furnace";
  m.positions = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}};
  // Wound so every front face points into the box.
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 7, 6}, {4, 6, 5}, {0, 4, 5}, {0, 5, 1},
                 {3, 2, 6}, {3, 6, 7}, {0, 3, 7}, {0, 7, 4}, {1, 5, 6}, {1, 6, 2}};
  std::vector<Mesh> ms;
  ms.push_back(std::move(m));
  return scene_of(std::move(ms), vec3(albedo), vec3(emission));
}

void GltfDocument::add_mesh(const std::vector<vec3>& positions, const std::vector<uint32_t>& indices, int material,
                            const std::string& name) {
  auto append = [&](const void* data, size_t bytes) {
    while (bin.size() % 4) bin.push_back(0);
    const size_t off = bin.size();
    bin.resize(off + bytes);
    std::memcpy(bin.data() + off, data, bytes);
    json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", off}, {"byteLength", bytes}});
    return int(json["bufferViews"].size()) - 1;
  };
  const int pv = append(positions.data(), positions.size() * sizeof(vec3));
  json["accessors"].push_back({{"bufferView", pv}, {"componentType", 5126}, {"count", positions.size()}, {"type", "VEC3"}});
  const int pa = int(json["accessors"].size()) - 1;
  const int iv = append(indices.data(), indices.size() * sizeof(uint32_t));
  json["accessors"].push_back({{"bufferView", iv}, {"componentType", 5125}, {"count", indices.size()}, {"type", "SCALAR"}});
  const int ia = int(json["accessors"].size()) - 1;
  json["meshes"].push_back(
      {{"name", name},
       {"primitives", nlohmann::json::array({{{"attributes", {{"POSITION", pa}}}, {"indices", ia}, {"mode", 4}, {"material", material}}})}});
  json["nodes"].push_back({{"name", name}, {"mesh", int(json["meshes"].size()) - 1}});
  const int scene = json.value("scene", 0);
  json["scenes"][scene]["nodes"].push_back(int(json["nodes"].size()) - 1);
  json["buffers"][0]["byteLength"] = bin.size();
}

void GltfDocument::wrap_roots(const dmat4& m) {
  const int scene = json.value("scene", 0);
  nlohmann::json& roots = json["scenes"][scene]["nodes"];
  std::vector<double> v(16);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) v[size_t(c * 4 + r)] = m[c][r];
  json["nodes"].push_back({{"name", "stability-root"}, {"matrix", v}, {"children", roots}});
  roots = nlohmann::json::array({int(json["nodes"].size()) - 1});
}

Scene GltfDocument::load(const LoadOptions& opt) const {
  // GLB 2.0: header, JSON chunk padded with spaces, BIN chunk padded with zeros.
  std::string text = json.dump();
  while (text.size() % 4) text.push_back(' ');
  std::vector<uint8_t> body = bin;
  while (body.size() % 4) body.push_back(0);
  std::vector<uint8_t> glb;
  put_u32(glb, 0x46546C67u);  // "glTF"
  put_u32(glb, 2);
  put_u32(glb, uint32_t(12 + 8 + text.size() + 8 + body.size()));
  put_u32(glb, uint32_t(text.size()));
  put_u32(glb, 0x4E4F534Au);  // "JSON"
  glb.insert(glb.end(), text.begin(), text.end());
  put_u32(glb, uint32_t(body.size()));
  put_u32(glb, 0x004E4942u);  // "BIN\0"
  glb.insert(glb.end(), body.begin(), body.end());
  return load_gltf_memory(std::span<const uint8_t>(glb.data(), glb.size()), "stability.glb", opt);
}

GltfDocument cornell_bunny_document(const std::string& scene_dir) {
  GltfDocument doc;
  const std::vector<uint8_t> text = read_file(scene_dir + "/cornell-bunny.gltf");
  doc.json = nlohmann::json::parse(text.begin(), text.end());
  const std::string uri = doc.json["buffers"][0]["uri"].get<std::string>();
  doc.bin = read_file(scene_dir + "/" + uri);
  doc.json["buffers"][0].erase("uri");  // buffer 0 of a GLB is its BIN chunk
  doc.json["buffers"][0]["byteLength"] = doc.bin.size();
  return doc;
}

Scene cornell_bunny(const std::string& scene_dir, const LoadOptions& opt) {
  return cornell_bunny_document(scene_dir).load(opt);
}

int instance_named(const Scene& scene, const std::string& name) {
  for (size_t i = 0; i < scene.instances.size(); ++i)
    if (scene.instances[i].name == name) return int(i);
  return -1;
}

int light_instance(const Scene& scene) {
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const Mesh& m = scene.meshes[scene.instances[i].mesh];
    for (uint32_t mat : m.triangle_material)
      if (scene.materials[mat].emissive()) return int(i);
  }
  return -1;
}

void shrink_light(Scene& scene, int inst, float factor) {
  Instance& in = scene.instances[size_t(inst)];
  Mesh& m = scene.meshes[in.mesh];
  dvec3 c(0.0);
  for (const vec3& p : m.positions) c += dvec3(p);
  c /= double(m.positions.size());
  for (vec3& p : m.positions) p = vec3(c + double(factor) * (dvec3(p) - c));
  // Same power: radiance × area is kept, each of the mesh's materials scaled once.
  std::vector<bool> scaled(scene.materials.size(), false);
  for (uint32_t mat : m.triangle_material) {
    if (scaled[mat]) continue;
    scaled[mat] = true;
    scene.materials[mat].emission /= factor * factor;
  }
  in.world_bounds = m.bounds().transformed(in.to_world);
}

void set_camera(Scene& scene, vec3 eye, float tilt_x, float tilt_y, float ortho_ymag, float yfov) {
  mat4 m = glm::translate(mat4(1.0f), eye);
  if (tilt_x != 0.0f) m = glm::rotate(m, tilt_x, vec3(1, 0, 0));
  if (tilt_y != 0.0f) m = glm::rotate(m, tilt_y, vec3(0, 1, 0));
  scene.cameras.resize(1);  // the one camera a render then uses
  Camera& cam = scene.cameras.front();
  cam.to_world = m;
  if (ortho_ymag > 0.0f) {
    cam.type = Camera::Type::Orthographic;
    cam.ymag = ortho_ymag;
  } else {
    cam.type = Camera::Type::Perspective;
    if (yfov > 0.0f) cam.yfov = yfov;
  }
}

}  // namespace tessera::stability
