#include "gltf_to_scene.h"

#include "geometric_normal.h"

#include <tiny_gltf.h>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <set>

namespace tessera {
namespace {

using u128 = unsigned __int128;

std::string idx(const char* array, int i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

bool finite(const mat4& m) {
  for (int c = 0; c < 4; ++c)
    if (!is_finite(vec3(m[c])) || !std::isfinite(m[c][3])) return false;
  return true;
}

/// A validated, strided view of an accessor's bytes.
struct AccessorView {
  const uint8_t* data = nullptr;
  size_t count = 0;
  size_t stride = 0;
  int component_type = 0;
};

class Converter {
 public:
  Converter(const tinygltf::Model& m, const std::string& name, const LoadOptions& opt)
      : m_(m), name_(name), opt_(opt) {}

  Scene run() {
    for (const std::string& ext : m_.extensionsRequired) {
      if (ext != "KHR_materials_emissive_strength")
        warn("extensionsRequired names '" + ext + "', which Tessera does not support: rendered without it");
    }
    for (const std::string& ext : m_.extensionsUsed) {
      if (ext == "KHR_materials_emissive_strength") continue;
      if (std::find(m_.extensionsRequired.begin(), m_.extensionsRequired.end(), ext) != m_.extensionsRequired.end()) continue;
      warn("extension '" + ext + "' is not supported and is ignored");
    }
    if (m_.scenes.empty()) fail("scenes", "the file has no scene to render");
    int si = opt_.scene_index >= 0 ? opt_.scene_index : (m_.defaultScene >= 0 ? m_.defaultScene : 0);
    if (si >= int(m_.scenes.size()))
      fail("scene", "scene index " + std::to_string(si) + " out of range (the file has " +
                        std::to_string(m_.scenes.size()) + " scenes)");
    if (m_.scenes.size() > 1) warn("the file has " + std::to_string(m_.scenes.size()) + " scenes; rendering scene " + std::to_string(si));

    const tinygltf::Scene& scene = m_.scenes[si];
    for (int root : scene.nodes) visit(root, dmat4(1.0), 0);
    place_instances();
    if (!out_.has_camera) default_camera();
    if (out_.instances.empty()) warn("the scene has no triangles: the image is black");
    if (out_.dropped_triangles > 0)
      warn(std::to_string(out_.dropped_triangles) + " degenerate or non-finite triangles dropped at load");
    for (std::string& w : out_.warnings) {
      const int n = warn_counts_[w];
      if (n > 1) w += " (" + std::to_string(n) + " times)";
    }
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(const std::string& field, const std::string& msg) const {
    throw InputError(InputError::Kind::Invalid, name_ + ": " + field, msg);
  }
  void warn(const std::string& w) {
    if (warn_counts_[w]++ == 0) out_.warnings.push_back(w);
  }

  static dmat4 local_transform(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) {
      dmat4 m;
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) m[c][r] = n.matrix[c * 4 + r];  // glTF is column-major
      return m;
    }
    dmat4 t(1.0), r(1.0), s(1.0);
    if (n.translation.size() == 3) t = glm::translate(dmat4(1.0), glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
    if (n.rotation.size() == 4) {
      glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);  // glTF stores x, y, z, w
      const double len = glm::length(q);
      if (len > 0.0) q /= len;
      r = glm::mat4_cast(q);
    }
    if (n.scale.size() == 3) s = glm::scale(dmat4(1.0), glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
    return t * r * s;
  }

  void visit(int node_index, const dmat4& parent, int depth) {
    if (node_index < 0 || node_index >= int(m_.nodes.size()))
      fail("nodes", "node index " + std::to_string(node_index) + " out of range");
    if (on_path_.count(node_index)) fail(idx("nodes", node_index), "the node hierarchy has a cycle");
    if (depth > 1024) fail(idx("nodes", node_index), "node hierarchy deeper than 1024");
    const tinygltf::Node& n = m_.nodes[node_index];
    if (!n.matrix.empty() && n.matrix.size() != 16) fail(idx("nodes", node_index) + ".matrix", "expected 16 numbers");
    const dmat4 world = parent * local_transform(n);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        if (!std::isfinite(world[c][r]))
          fail(idx("nodes", node_index) + (n.matrix.empty() ? ".translation/rotation/scale" : ".matrix"),
               "the node's world transform is not finite (NaN or Inf)");
    if (n.mesh >= 0) {
      const int mi = mesh(n.mesh);
      if (mi >= 0) {
        // The renderer works in float: finite in double is not enough (a
        // scale of 1e39 becomes inf), and the inverse must be finite too.
        const mat4 wf(world);
        if (!finite(wf))
          fail(idx("nodes", node_index), "the node's world transform is not finite in single precision (beyond ±3.4e38)");
        if (std::abs(glm::determinant(glm::dmat3(world))) == 0.0 || !finite(glm::inverse(wf)))
          warn(idx("nodes", node_index) + ": singular transform (zero scale); the instance is skipped");
        else
          pending_.push_back({uint32_t(mi), world, n.name});
      }
    }
    if (n.camera >= 0 && !out_.has_camera) camera(n.camera, world, node_index);
    if (!n.extensions.empty()) {
      for (const auto& [ext, v] : n.extensions) {
        (void)v;
        warn(idx("nodes", node_index) + ": extension '" + ext + "' ignored");
      }
    }
    on_path_.insert(node_index);
    for (int child : n.children) visit(child, world, depth + 1);
    on_path_.erase(node_index);
  }

  void camera(int ci, const dmat4& world, int node_index) {
    if (ci >= int(m_.cameras.size())) fail(idx("nodes", node_index) + ".camera", "camera index out of range");
    const tinygltf::Camera& c = m_.cameras[ci];
    Camera cam;
    // Keep only the rigid part: a scaled camera node must not skew the rays.
    glm::dvec3 x(world[0]), y(world[1]);
    x = glm::normalize(x);
    y = glm::normalize(y - glm::dot(y, x) * x);
    const glm::dvec3 z = glm::cross(x, y);
    dmat4 rigid(1.0);
    rigid[0] = glm::dvec4(x, 0.0);
    rigid[1] = glm::dvec4(y, 0.0);
    rigid[2] = glm::dvec4(z, 0.0);
    rigid[3] = world[3];
    cam.to_world = mat4(rigid);
    camera_world_ = rigid;
    if (!finite(cam.to_world)) fail(idx("nodes", node_index), "the camera's world transform is not finite in single precision");
    if (c.type == "orthographic") {
      cam.type = Camera::Type::Orthographic;
      cam.ymag = float(c.orthographic.ymag);
      if (!(cam.ymag > 0.0f) || !std::isfinite(cam.ymag)) fail(idx("cameras", ci) + ".orthographic.ymag", "must be > 0");
    } else {
      cam.type = Camera::Type::Perspective;
      cam.yfov = float(c.perspective.yfov);
      if (!(cam.yfov > 0.0f && cam.yfov < kPi)) fail(idx("cameras", ci) + ".perspective.yfov", "must be in (0, pi)");
    }
    out_.camera = cam;
    out_.has_camera = true;
  }

  /// Adds the instances found by visit(), in double until each transform is
  /// final. A scene whose centre lies far from the file's origin compared to
  /// its size (e.g. placed at 1e5 by its nodes) is moved, camera included, so
  /// its centre is the world origin: float world coordinates then carry
  /// precision in proportion to the scene, not to the offset (a 2-unit box at
  /// 1e5 would otherwise round positions to 1/128). Only done when it gains at
  /// least 3 bits, since it turns identity instances into translated ones.
  void place_instances() {
    dvec3 origin(0.0);
    if (opt_.rebase && !pending_.empty()) {
      std::map<uint32_t, AABB> mesh_bounds;
      glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
      for (const PendingInstance& p : pending_) {
        auto [it, fresh] = mesh_bounds.try_emplace(p.mesh);
        if (fresh) it->second = out_.meshes[p.mesh].bounds();
        const AABB& b = it->second;
        for (int i = 0; i < 8; ++i) {
          const dvec3 c((i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z);
          const dvec3 w = dvec3(p.world * glm::dvec4(c, 1.0));
          lo = glm::min(lo, w);
          hi = glm::max(hi, w);
        }
      }
      const dvec3 centre = 0.5 * (lo + hi);
      const double size = std::max(hi.x - lo.x, std::max(hi.y - lo.y, hi.z - lo.z));
      const double offset = std::max(std::abs(centre.x), std::max(std::abs(centre.y), std::abs(centre.z)));
      if (offset > 4.0 * size) {
        origin = centre;
        char buf[160];
        std::snprintf(buf, sizeof buf, "the scene lies far from its origin (centre at %.6g, %.6g, %.6g): rendered around its centre for float precision",
                      centre.x, centre.y, centre.z);
        warn(buf);
      }
    }
    const dmat4 shift = glm::translate(dmat4(1.0), -origin);
    for (const PendingInstance& p : pending_) out_.add_instance(p.mesh, origin == dvec3(0.0) ? p.world : shift * p.world, p.name);
    if (out_.has_camera) out_.camera.to_world = mat4(shift * camera_world_);
    out_.origin_in_file = origin;
  }

  void default_camera() {
    warn("the scene has no camera: a default camera looks at the scene's bounds from +z");
    const AABB b = out_.world_bounds();
    Camera cam;
    const vec3 c = b.empty() ? vec3(0.0f) : b.center();
    const float r = b.empty() ? 1.0f : 0.5f * glm::length(b.extent());
    const float dist = r / std::sin(0.5f * cam.yfov) + (b.empty() ? 0.0f : 0.5f * b.extent().z);
    cam.to_world = glm::translate(mat4(1.0f), c + vec3(0.0f, 0.0f, std::max(dist, 1e-3f)));
    out_.camera = cam;
  }

  AccessorView accessor(int ai, const std::string& field, int want_type) {
    if (ai < 0 || ai >= int(m_.accessors.size())) fail(field, "accessor index " + std::to_string(ai) + " out of range");
    const tinygltf::Accessor& a = m_.accessors[ai];
    const std::string af = idx("accessors", ai);
    if (a.sparse.isSparse) fail(af, "sparse accessors are not supported yet");
    if (a.type != want_type) fail(af + ".type", "unexpected accessor type for " + field);
    if (a.bufferView < 0 || a.bufferView >= int(m_.bufferViews.size())) fail(af + ".bufferView", "missing or out of range");
    const tinygltf::BufferView& bv = m_.bufferViews[a.bufferView];
    const std::string bvf = idx("bufferViews", a.bufferView);
    if (bv.buffer < 0 || bv.buffer >= int(m_.buffers.size())) fail(bvf + ".buffer", "out of range");
    const tinygltf::Buffer& buf = m_.buffers[bv.buffer];
    const int csize = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    const int ncomp = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    if (csize <= 0 || ncomp <= 0) fail(af + ".componentType", "invalid component type");
    const size_t elem = size_t(csize) * size_t(ncomp);
    const size_t stride = bv.byteStride ? bv.byteStride : elem;
    if (stride < elem) fail(bvf + ".byteStride", "smaller than one element (" + std::to_string(elem) + " bytes)");
    // Checked arithmetic: hostile counts must not overflow into a small size.
    u128 end = u128(a.byteOffset) + elem;
    if (a.count > 0) end += u128(a.count - 1) * stride;
    if (a.count == 0) end = a.byteOffset;
    if (end > bv.byteLength)
      fail(af, "count " + std::to_string(a.count) + " with offset " + std::to_string(a.byteOffset) +
                   " overruns " + bvf + " (" + std::to_string(bv.byteLength) + " bytes)");
    if (u128(bv.byteOffset) + bv.byteLength > buf.data.size())
      fail(bvf, "overruns " + idx("buffers", bv.buffer) + " (" + std::to_string(buf.data.size()) + " bytes loaded)");
    AccessorView v;
    v.data = buf.data.data() + bv.byteOffset + a.byteOffset;
    v.count = a.count;
    v.stride = stride;
    v.component_type = a.componentType;
    return v;
  }

  uint32_t material(int gi) {
    if (gi < 0) {
      if (default_material_ < 0) {
        warn("primitives without a material use glTF's default (white; metallic 1 rendered as Lambertian)");
        Material mat;
        mat.name = "default";
        mat.base_color = vec3(1.0f);
        default_material_ = int(out_.materials.size());
        out_.materials.push_back(mat);
      }
      return uint32_t(default_material_);
    }
    if (auto it = material_map_.find(gi); it != material_map_.end()) return it->second;
    if (gi >= int(m_.materials.size())) fail("materials", "material index " + std::to_string(gi) + " out of range");
    const tinygltf::Material& g = m_.materials[gi];
    const std::string f = idx("materials", gi) + (g.name.empty() ? "" : " '" + g.name + "'");
    Material mat;
    mat.name = g.name;
    const auto& pbr = g.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() >= 3)
      mat.base_color = glm::clamp(vec3(float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]), float(pbr.baseColorFactor[2])), 0.0f, 1.0f);
    if (!std::isfinite(mat.base_color.x + mat.base_color.y + mat.base_color.z)) fail(f + ".baseColorFactor", "not finite");
    if (pbr.metallicFactor > 0.0) warn(f + ": metallicFactor " + std::to_string(pbr.metallicFactor) + " not supported yet, rendered as Lambertian");
    if (pbr.baseColorTexture.index >= 0) warn(f + ": baseColorTexture ignored (textures not supported yet)");
    if (pbr.metallicRoughnessTexture.index >= 0) warn(f + ": metallicRoughnessTexture ignored (textures not supported yet)");
    if (g.normalTexture.index >= 0) warn(f + ": normalTexture ignored (textures not supported yet)");
    if (g.occlusionTexture.index >= 0) warn(f + ": occlusionTexture ignored");
    if (g.emissiveTexture.index >= 0) warn(f + ": emissiveTexture ignored (textures not supported yet)");
    if (g.alphaMode != "OPAQUE" && !g.alphaMode.empty()) warn(f + ": alphaMode " + g.alphaMode + " not supported, rendered opaque");
    float strength = 1.0f;
    for (const auto& [ext, v] : g.extensions) {
      if (ext == "KHR_materials_emissive_strength") {
        if (v.Has("emissiveStrength") && v.Get("emissiveStrength").IsNumber()) strength = float(v.Get("emissiveStrength").GetNumberAsDouble());
        if (!(strength >= 0.0f) || !std::isfinite(strength)) fail(f + ".extensions.KHR_materials_emissive_strength.emissiveStrength", "must be a finite number >= 0");
      } else {
        warn(f + ": extension '" + ext + "' not supported, ignored");
      }
    }
    if (g.emissiveFactor.size() == 3) {
      mat.emission = vec3(float(g.emissiveFactor[0]), float(g.emissiveFactor[1]), float(g.emissiveFactor[2])) * strength;
      if (!is_finite(mat.emission) || glm::any(glm::lessThan(mat.emission, vec3(0.0f)))) fail(f + ".emissiveFactor", "must be finite and >= 0");
    }
    if (mat.emissive() && g.doubleSided) warn(f + ": doubleSided emission is rendered one-sided (front face)");
    const uint32_t id = uint32_t(out_.materials.size());
    out_.materials.push_back(mat);
    material_map_[gi] = id;
    return id;
  }

  /// Converts a glTF mesh on first use; −1 when it has no renderable triangle.
  int mesh(int gi) {
    if (auto it = mesh_map_.find(gi); it != mesh_map_.end()) return it->second;
    if (gi >= int(m_.meshes.size())) fail("meshes", "mesh index " + std::to_string(gi) + " out of range");
    const tinygltf::Mesh& gm = m_.meshes[gi];
    Mesh mesh;
    mesh.name = gm.name;
    for (size_t pi = 0; pi < gm.primitives.size(); ++pi) primitive(gi, int(pi), gm.primitives[pi], mesh);
    int id = -1;
    if (!mesh.triangles.empty()) {
      id = int(out_.meshes.size());
      out_.meshes.push_back(std::move(mesh));
    }
    mesh_map_[gi] = id;
    return id;
  }

  void primitive(int mi, int pi, const tinygltf::Primitive& p, Mesh& mesh) {
    const std::string f = idx("meshes", mi) + "." + idx("primitives", pi);
    if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != TINYGLTF_MODE_TRIANGLE_STRIP && p.mode != TINYGLTF_MODE_TRIANGLE_FAN && p.mode != -1) {
      warn(f + ": primitive mode " + std::to_string(p.mode) + " (points or lines) ignored");
      return;
    }
    auto pos_it = p.attributes.find("POSITION");
    if (pos_it == p.attributes.end()) fail(f + ".attributes", "POSITION is required");
    for (const auto& [attr, a] : p.attributes) {
      (void)a;
      if (attr == "NORMAL") warn("vertex normals (NORMAL) ignored: shading uses geometric normals");
      else if (attr.rfind("TEXCOORD_", 0) == 0 || attr == "TANGENT") continue;  // unused without textures
      else if (attr.rfind("COLOR_", 0) == 0) warn("vertex colours (" + attr + ") not supported yet, ignored");
    }
    if (!p.targets.empty()) warn(f + ": morph targets ignored");
    const AccessorView pos = accessor(pos_it->second, f + ".attributes.POSITION", TINYGLTF_TYPE_VEC3);
    if (pos.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT) fail(idx("accessors", pos_it->second) + ".componentType", "POSITION must be FLOAT (5126)");
    if (pos.count > 0xffffffffull) fail(idx("accessors", pos_it->second), "too many vertices");

    const uint32_t base = uint32_t(mesh.positions.size());
    mesh.positions.reserve(base + pos.count);
    for (size_t i = 0; i < pos.count; ++i) {
      float v[3];
      std::memcpy(v, pos.data + i * pos.stride, sizeof v);
      mesh.positions.emplace_back(v[0], v[1], v[2]);
    }

    std::vector<uint32_t> ind;
    if (p.indices >= 0) {
      const AccessorView iv = accessor(p.indices, f + ".indices", TINYGLTF_TYPE_SCALAR);
      ind.resize(iv.count);
      for (size_t i = 0; i < iv.count; ++i) {
        const uint8_t* src = iv.data + i * iv.stride;
        uint32_t x;
        switch (iv.component_type) {
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: x = *src; break;
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t s; std::memcpy(&s, src, 2); x = s; break; }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: std::memcpy(&x, src, 4); break;
          default: fail(idx("accessors", p.indices) + ".componentType", "indices must be unsigned byte, short or int");
        }
        if (x >= pos.count)
          fail(f + ".indices", "index " + std::to_string(x) + " at position " + std::to_string(i) +
                                   " out of range (" + std::to_string(pos.count) + " vertices)");
        ind[i] = x;
      }
    } else {
      ind.resize(pos.count);
      for (size_t i = 0; i < pos.count; ++i) ind[i] = uint32_t(i);
    }

    const uint32_t mat = material(p.material);
    auto emit = [&](uint32_t a, uint32_t b, uint32_t c) {
      const vec3& p0 = mesh.positions[base + a];
      const vec3& p1 = mesh.positions[base + b];
      const vec3& p2 = mesh.positions[base + c];
      // Zero-area, collinear, repeated-vertex and NaN/Inf triangles never reach
      // the BVH. The cross product is taken in double: exactly zero only when
      // the triangle is (FMA contraction of a float one is not).
      if (!is_finite(p0) || !is_finite(p1) || !is_finite(p2) || triangle_cross(p0, p1, p2) == dvec3(0.0)) {
        out_.dropped_triangles++;
        return;
      }
      mesh.triangles.emplace_back(base + a, base + b, base + c);
      mesh.triangle_material.push_back(mat);
    };
    const int mode = p.mode == -1 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (ind.size() % 3 != 0) warn(f + ": index count not a multiple of 3; the remainder is ignored");
      for (size_t i = 0; i + 2 < ind.size(); i += 3) emit(ind[i], ind[i + 1], ind[i + 2]);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (size_t i = 0; i + 2 < ind.size(); ++i) {
        if (i % 2 == 0) emit(ind[i], ind[i + 1], ind[i + 2]);
        else emit(ind[i + 1], ind[i], ind[i + 2]);
      }
    } else {
      for (size_t i = 1; i + 1 < ind.size(); ++i) emit(ind[0], ind[i], ind[i + 1]);
    }
  }

  const tinygltf::Model& m_;
  std::string name_;
  LoadOptions opt_;
  Scene out_;
  std::map<int, int> mesh_map_;
  std::map<int, uint32_t> material_map_;
  int default_material_ = -1;
  std::set<int> on_path_;
  struct PendingInstance {
    uint32_t mesh;
    dmat4 world;
    std::string name;
  };
  std::vector<PendingInstance> pending_;
  dmat4 camera_world_{1.0};
  std::map<std::string, int> warn_counts_;
};

}  // namespace

Scene gltf_to_scene(const tinygltf::Model& model, const std::string& name, const LoadOptions& opt) {
  return Converter(model, name, opt).run();
}

}  // namespace tessera
