#include "support/test_scenes.h"

#include "server/base64.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace tessera::test {

std::string source_path(const std::string& rel) { return std::string(TESSERA_SOURCE_DIR) + "/" + rel; }

std::string base64(const void* data, size_t size) {
  return server::base64_encode(static_cast<const uint8_t*>(data), size);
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

int GltfBuilder::material_json(const nlohmann::json& m) {
  materials_.push_back(m);
  return int(materials_.size()) - 1;
}

int GltfBuilder::mesh(const std::vector<vec3>& positions, const std::vector<uint32_t>& indices, int material) {
  PrimitiveSpec p;
  p.positions = positions;
  p.indices = indices;
  p.material = material;
  return mesh(std::vector<PrimitiveSpec>{p});
}

int GltfBuilder::mesh(const std::vector<PrimitiveSpec>& primitives) {
  meshes_.push_back(primitives);
  return int(meshes_.size()) - 1;
}

int GltfBuilder::image(const std::vector<uint8_t>& encoded, const std::string& mime, ImageStore where) {
  images_.push_back({encoded, mime, where, {}});
  return int(images_.size()) - 1;
}

int GltfBuilder::image_uri(const std::string& uri) {
  images_.push_back({{}, {}, ImageStore::DataUri, uri});
  return int(images_.size()) - 1;
}

int GltfBuilder::sampler(int wrap_s, int wrap_t, int mag_filter) {
  nlohmann::json s = {{"wrapS", wrap_s}, {"wrapT", wrap_t}};
  if (mag_filter >= 0) s["magFilter"] = mag_filter;
  samplers_.push_back(s);
  return int(samplers_.size()) - 1;
}

int GltfBuilder::texture(int image, int sampler) {
  nlohmann::json t = {{"source", image}};
  if (sampler >= 0) t["sampler"] = sampler;
  textures_.push_back(t);
  return int(textures_.size()) - 1;
}

int GltfBuilder::light(const nlohmann::json& light, const mat4& m) {
  lights_.push_back(light);
  use_extension("KHR_lights_punctual");
  nlohmann::json n = {{"extensions", {{"KHR_lights_punctual", {{"light", int(lights_.size()) - 1}}}}}};
  if (m != mat4(1.0f)) {
    std::vector<float> v(16);
    std::memcpy(v.data(), glm::value_ptr(m), sizeof(float) * 16);
    n["matrix"] = v;
  }
  nodes_.push_back(n);
  return int(nodes_.size()) - 1;
}

void GltfBuilder::use_extension(const std::string& name, bool required) {
  if (std::find(extensions_used_.begin(), extensions_used_.end(), name) == extensions_used_.end())
    extensions_used_.push_back(name);
  if (required && std::find(extensions_required_.begin(), extensions_required_.end(), name) == extensions_required_.end())
    extensions_required_.push_back(name);
}

int GltfBuilder::scene(const std::vector<int>& nodes) {
  extra_scenes_.push_back({{"nodes", nodes}});
  return int(extra_scenes_.size());  // scene 0 is the default one
}

void GltfBuilder::parent(int parent, int child) {
  auto& n = nodes_[size_t(parent)];
  if (!n.contains("children")) n["children"] = nlohmann::json::array();
  n["children"].push_back(child);
  if (is_child_.size() < nodes_.size()) is_child_.resize(nodes_.size(), false);
  is_child_[size_t(child)] = true;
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

nlohmann::json GltfBuilder::document(std::vector<uint8_t>& bin) const {
  using nlohmann::json;
  json accessors = json::array(), views = json::array(), meshes = json::array(), images = json::array();
  auto append = [&](const void* data, size_t bytes) {
    while (bin.size() % 4) bin.push_back(0);
    const size_t off = bin.size();
    bin.resize(off + bytes);
    if (bytes) std::memcpy(bin.data() + off, data, bytes);
    views.push_back({{"buffer", 0}, {"byteOffset", off}, {"byteLength", bytes}});
    return int(views.size()) - 1;
  };
  auto float_accessor = [&](const float* data, size_t count, int ncomp, const char* type) {
    const int v = append(data, count * size_t(ncomp) * sizeof(float));
    accessors.push_back({{"bufferView", v}, {"componentType", 5126}, {"count", count}, {"type", type}});
    return int(accessors.size()) - 1;
  };
  for (const std::vector<PrimitiveSpec>& mesh : meshes_) {
    json prims = json::array();
    for (const PrimitiveSpec& m : mesh) {
      AABB b;
      for (const vec3& p : m.positions) b.extend(p);
      const int pa = float_accessor(m.positions.empty() ? nullptr : &m.positions[0].x, m.positions.size(), 3, "VEC3");
      if (!m.positions.empty()) {
        accessors[size_t(pa)]["min"] = {b.lo.x, b.lo.y, b.lo.z};
        accessors[size_t(pa)]["max"] = {b.hi.x, b.hi.y, b.hi.z};
      }
      json attrs = {{"POSITION", pa}};
      if (!m.normals.empty()) attrs["NORMAL"] = float_accessor(&m.normals[0].x, m.normals.size(), 3, "VEC3");
      if (!m.tangents.empty()) attrs["TANGENT"] = float_accessor(&m.tangents[0].x, m.tangents.size(), 4, "VEC4");
      if (!m.uv0.empty()) attrs["TEXCOORD_0"] = float_accessor(&m.uv0[0].x, m.uv0.size(), 2, "VEC2");
      if (!m.uv1.empty()) attrs["TEXCOORD_1"] = float_accessor(&m.uv1[0].x, m.uv1.size(), 2, "VEC2");
      if (!m.colors.empty()) attrs["COLOR_0"] = float_accessor(&m.colors[0].x, m.colors.size(), 4, "VEC4");
      json prim = {{"attributes", attrs}, {"mode", m.mode}};
      if (!m.indices.empty()) {
        const int iv = append(m.indices.data(), m.indices.size() * sizeof(uint32_t));
        accessors.push_back({{"bufferView", iv}, {"componentType", 5125}, {"count", m.indices.size()}, {"type", "SCALAR"}});
        prim["indices"] = int(accessors.size()) - 1;
      }
      if (m.material >= 0) prim["material"] = m.material;
      prims.push_back(prim);
    }
    meshes.push_back({{"primitives", prims}});
  }
  for (const ImageData& im : images_) {
    if (!im.uri.empty()) images.push_back({{"uri", im.uri}});
    else if (im.where == ImageStore::BufferView)
      images.push_back({{"bufferView", append(im.bytes.data(), im.bytes.size())}, {"mimeType", im.mime}});
    else
      images.push_back({{"uri", "data:" + im.mime + ";base64," + base64(im.bytes.data(), im.bytes.size())}});
  }
  json scene_nodes = json::array();
  for (size_t i = 0; i < nodes_.size(); ++i)
    if (i >= is_child_.size() || !is_child_[i]) scene_nodes.push_back(i);
  json scenes = json::array({{{"nodes", scene_nodes}}});
  for (const json& sc : extra_scenes_) scenes.push_back(sc);
  json doc = {{"asset", {{"version", "2.0"}}},
              {"scene", 0},
              {"scenes", scenes},
              {"nodes", nodes_},
              {"meshes", meshes},
              {"materials", materials_},
              {"accessors", accessors},
              {"bufferViews", views},
              {"extensionsUsed", extensions_used_}};
  if (!extensions_required_.empty()) doc["extensionsRequired"] = extensions_required_;
  if (!cameras_.empty()) doc["cameras"] = cameras_;
  if (!images.empty()) doc["images"] = images;
  if (!textures_.empty()) doc["textures"] = textures_;
  if (!samplers_.empty()) doc["samplers"] = samplers_;
  if (!lights_.empty()) doc["extensions"] = {{"KHR_lights_punctual", {{"lights", lights_}}}};
  return doc;
}

nlohmann::json GltfBuilder::json() const {
  std::vector<uint8_t> bin;
  nlohmann::json doc = document(bin);
  doc["buffers"] = nlohmann::json::array(
      {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin.data(), bin.size())}}});
  return doc;
}

std::vector<uint8_t> GltfBuilder::glb() const {
  std::vector<uint8_t> bin;
  nlohmann::json doc = document(bin);
  while (bin.size() % 4) bin.push_back(0);
  doc["buffers"] = nlohmann::json::array({{{"byteLength", bin.size()}}});
  std::string js = doc.dump();
  while (js.size() % 4) js.push_back(' ');
  std::vector<uint8_t> out;
  auto u32 = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
  };
  u32(0x46546C67);  // "glTF"
  u32(2);
  u32(uint32_t(12 + 8 + js.size() + 8 + bin.size()));
  u32(uint32_t(js.size()));
  u32(0x4E4F534A);  // "JSON"
  out.insert(out.end(), js.begin(), js.end());
  u32(uint32_t(bin.size()));
  u32(0x004E4942);  // "BIN\0"
  out.insert(out.end(), bin.begin(), bin.end());
  return out;
}

void GltfBuilder::write(const std::string& path) const {
  std::ofstream f(path, std::ios::binary);
  f << text();
  if (!f) throw std::runtime_error("cannot write " + path);
}

namespace {

/// `pixels` (in spec.format) encoded in memory by OpenImageIO's `format`
/// writer ("png", "jpeg"); `what` names the format in errors, and `file`
/// is the name the writer is opened with.
std::vector<uint8_t> encode_image(const char* format, const char* what, const char* file, const OIIO::ImageSpec& spec,
                                  const void* pixels) {
  std::vector<unsigned char> buf;
  OIIO::Filesystem::IOVecOutput vec(buf);
  auto out = OIIO::ImageOutput::create(format);
  if (!out) throw std::runtime_error(std::string("no ") + what + " writer");
  out->set_ioproxy(&vec);
  if (!out->open(file, spec) || !out->write_image(spec.format, pixels) || !out->close())
    throw std::runtime_error(std::string(what) + " encoding failed: " + out->geterror());
  return std::vector<uint8_t>(buf.begin(), buf.end());
}

}  // namespace

std::vector<uint8_t> encode_png(int width, int height, int channels, const std::vector<uint8_t>& pixels) {
  OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:UnassociatedAlpha", 1);  // the pixels are straight alpha: no un-premultiplying
  return encode_image("png", "PNG", "test.png", spec, pixels.data());
}

std::vector<uint8_t> encode_jpeg(int width, int height, const std::vector<uint8_t>& rgb) {
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("CompressionQuality", 100);
  return encode_image("jpeg", "JPEG", "test.jpg", spec, rgb.data());
}

std::vector<uint8_t> encode_png16(int width, int height, const std::vector<uint16_t>& grey) {
  const OIIO::ImageSpec spec(width, height, 1, OIIO::TypeDesc::UINT16);
  return encode_image("png", "PNG", "test.png", spec, grey.data());
}

FilmMean film_mean(const Film& film) {
  FilmMean m;
  dvec3 var(0.0);
  const auto& px = film.pixels();
  for (const FilmPixel& p : px) {
    for (int c = 0; c < 3; ++c) {
      m.mean[c] += p.mean(c);
      var[c] += p.variance_of_mean(c);
    }
  }
  const double n = double(px.size());
  m.mean /= n;
  for (int c = 0; c < 3; ++c) m.stderr_[c] = std::sqrt(var[c]) / n;
  return m;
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

int box_mesh(GltfBuilder& b, vec3 lo, vec3 hi, int material) {
  std::vector<vec3> p;
  for (int i = 0; i < 8; ++i) p.push_back(vec3((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z));
  // Outward faces, counter-clockwise seen from outside.
  const std::vector<uint32_t> idx = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                                     2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  return b.mesh(p, idx, material);
}

}  // namespace tessera::test
