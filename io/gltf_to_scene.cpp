#include "io/gltf_to_scene.h"

#include "core/geometric_normal.h"
#include "io/gltf_accessors.h"
#include "io/gltf_materials.h"
#include "io/scene_budget.h"

#include <tiny_gltf.h>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <set>

namespace tessera {
namespace {

std::string idx(const char* array, int i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

bool finite(const mat4& m) {
  for (int c = 0; c < 4; ++c)
    if (!is_finite(vec3(m[c])) || !std::isfinite(m[c][3])) return false;
  return true;
}

/// Extensions whose meaning Tessera renders (others are named in a warning).
bool supported_extension(const std::string& e) {
  return gltf::known_material_extension(e) || e == "KHR_texture_transform" || e == "KHR_lights_punctual";
}

class Converter {
 public:
  Converter(const tinygltf::Model& m, const std::string& name, const LoadOptions& opt, const ImageFileReader& read_image,
            bool decode_textures)
      : m_(m), name_(name), opt_(opt), read_image_(read_image), decode_textures_(decode_textures) {}

  [[nodiscard]] uint64_t bytes_charged() const { return budget_.used(); }

  Scene run() {
    for (const std::string& ext : m_.extensionsRequired) {
      if (!supported_extension(ext))
        warn("extensionsRequired names '" + ext + "', which Tessera does not support: rendered without it");
    }
    for (const std::string& ext : m_.extensionsUsed) {
      if (supported_extension(ext)) continue;
      if (std::find(m_.extensionsRequired.begin(), m_.extensionsRequired.end(), ext) != m_.extensionsRequired.end()) continue;
      warn("extension '" + ext + "' is not supported and is ignored");
    }
    if (m_.scenes.empty()) fail("scenes", "the file has no scene to render");
    int si = opt_.scene_index >= 0 ? opt_.scene_index : (m_.defaultScene >= 0 ? m_.defaultScene : 0);
    if (si >= int(m_.scenes.size()))
      fail("scene", "scene index " + std::to_string(si) + " out of range (the file has " +
                        std::to_string(m_.scenes.size()) + " scenes)");
    if (!m_.animations.empty())
      warn(std::to_string(m_.animations.size()) + " animations ignored: the scene renders in its rest pose");
    if (m_.scenes.size() > 1) warn("the file has " + std::to_string(m_.scenes.size()) + " scenes; rendering scene " + std::to_string(si));

    const tinygltf::Scene& scene = m_.scenes[si];
    for (int root : scene.nodes) visit(root, dmat4(1.0), 0);
    place_instances();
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
    // Counted per visit: shared children multiply, and each visit costs.
    if (++nodes_visited_ > opt_.max_nodes)
      fail(idx("nodes", node_index), "the scene visits more than " + std::to_string(opt_.max_nodes) +
                                         " nodes, the limit (a node reached through several parents counts each time)");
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
        else {
          budget_.charge(sizeof(PendingInstance) + sizeof(Instance) + 2 * n.name.size(), idx("nodes", node_index), "an instance");
          pending_.push_back({uint32_t(mi), world, n.name});
        }
      }
    }
    if (n.camera >= 0) camera(n.camera, world, node_index);
    for (const auto& [ext, v] : n.extensions) {
      if (ext == "KHR_lights_punctual") light(v, world, node_index);
      else warn(idx("nodes", node_index) + ": extension '" + ext + "' ignored");
    }
    if (n.skin >= 0) warn(idx("nodes", node_index) + ": skin ignored (rendered in the bind pose)");
    on_path_.insert(node_index);
    for (int child : n.children) visit(child, world, depth + 1);
    on_path_.erase(node_index);
  }

  /// A KHR_lights_punctual light placed by its node (position and −z
  /// direction; the node's scale does not change range or intensity).
  void light(const tinygltf::Value& ext, const dmat4& world, int node_index) {
    const std::string f = idx("nodes", node_index) + ".extensions.KHR_lights_punctual";
    if (!ext.IsObject() || !ext.Has("light") || !ext.Get("light").IsInt()) fail(f + ".light", "expected a light index");
    const int li = ext.Get("light").Get<int>();
    if (li < 0 || li >= int(m_.lights.size()))
      fail(f + ".light", "light index " + std::to_string(li) + " out of range (the file has " +
                             std::to_string(m_.lights.size()) + " lights)");
    const tinygltf::Light& g = m_.lights[li];
    const std::string lf = "extensions.KHR_lights_punctual." + idx("lights", li);
    PunctualLight pl;
    pl.name = g.name;
    vec3 color(1.0f);
    if (!g.color.empty()) {
      if (g.color.size() != 3) fail(lf + ".color", "expected 3 numbers");
      color = vec3(float(g.color[0]), float(g.color[1]), float(g.color[2]));
    }
    if (!is_finite(color) || glm::any(glm::lessThan(color, vec3(0.0f)))) fail(lf + ".color", "must be finite and >= 0");
    if (!std::isfinite(g.intensity) || g.intensity < 0.0) fail(lf + ".intensity", "must be a finite number >= 0");
    pl.intensity = color * float(g.intensity);
    if (!std::isfinite(g.range) || g.range < 0.0) fail(lf + ".range", "must be > 0 (or absent for infinite)");
    pl.range = float(g.range);
    pl.position = vec3(world[3]);
    const glm::dvec3 dir = glm::dmat3(world) * glm::dvec3(0.0, 0.0, -1.0);
    if (!(glm::length(dir) > 0.0)) fail(idx("nodes", node_index), "a light's node transform collapses its direction");
    pl.direction = vec3(glm::normalize(dir));
    if (g.type == "point") {
      pl.type = PunctualLight::Type::Point;
    } else if (g.type == "spot") {
      pl.type = PunctualLight::Type::Spot;
      const double inner = g.spot.innerConeAngle, outer = g.spot.outerConeAngle;
      if (!std::isfinite(inner) || !std::isfinite(outer) || inner < 0.0 || outer <= 0.0 || outer > 0.5 * kPi + 1e-6 ||
          inner >= outer)
        fail(lf + ".spot", "cone angles must satisfy 0 <= innerConeAngle < outerConeAngle <= pi/2");
      pl.set_cone(float(inner), float(outer));
    } else if (g.type == "directional") {
      pl.type = PunctualLight::Type::Directional;
      if (g.range > 0.0) warn(lf + ": range is ignored for a directional light");
    } else {
      fail(lf + ".type", "'" + g.type + "' is not point, spot or directional");
    }
    if (pl.intensity == vec3(0.0f)) return;  // emits nothing
    out_.punctual_lights.push_back(std::move(pl));
    light_positions_.push_back(dvec3(world[3]));  // rebased with the instances
  }

  /// A camera's aspect ratio as recorded: the render never obeys it (the image
  /// size decides), so a missing or unusable value is 0, not an error.
  static float aspect_hint(double a) {
    const float f = float(a);
    return std::isfinite(a) && f > 0.0f && std::isfinite(f) ? f : 0.0f;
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
    cam.node = node_index;
    if (!finite(cam.to_world)) fail(idx("nodes", node_index), "the camera's world transform is not finite in single precision");
    if (c.type == "orthographic") {
      cam.type = Camera::Type::Orthographic;
      cam.ymag = float(c.orthographic.ymag);
      if (!(cam.ymag > 0.0f) || !std::isfinite(cam.ymag)) fail(idx("cameras", ci) + ".orthographic.ymag", "must be > 0");
      cam.aspect_ratio = aspect_hint(std::abs(c.orthographic.xmag) / c.orthographic.ymag);
    } else {
      cam.type = Camera::Type::Perspective;
      cam.yfov = float(c.perspective.yfov);
      if (!(cam.yfov > 0.0f && cam.yfov < kPi)) fail(idx("cameras", ci) + ".perspective.yfov", "must be in (0, pi)");
      cam.aspect_ratio = aspect_hint(c.perspective.aspectRatio);
    }
    out_.cameras.push_back(cam);
    camera_worlds_.push_back(rigid);
  }

  /// Adds the instances found by visit(), in double until each transform is
  /// final (and moves the camera and punctual lights with them). A scene whose centre lies far from the file's origin compared to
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
    for (size_t i = 0; i < out_.cameras.size(); ++i) out_.cameras[i].to_world = mat4(shift * camera_worlds_[i]);
    for (size_t i = 0; i < out_.punctual_lights.size(); ++i)
      out_.punctual_lights[i].position = vec3(light_positions_[i] - origin);
    out_.origin_in_file = origin;
  }

  /// Converts a glTF mesh on first use; −1 when it has no renderable triangle.
  int mesh(int gi) {
    if (auto it = mesh_map_.find(gi); it != mesh_map_.end()) return it->second;
    if (gi >= int(m_.meshes.size())) fail("meshes", "mesh index " + std::to_string(gi) + " out of range");
    const tinygltf::Mesh& gm = m_.meshes[gi];
    Mesh mesh;
    mesh.name = gm.name;
    vertex_sets_.clear();
    for (size_t pi = 0; pi < gm.primitives.size(); ++pi) primitive(gi, int(pi), gm.primitives[pi], mesh);
    finish_attributes(mesh);
    int id = -1;
    if (!mesh.triangles.empty()) {
      id = int(out_.meshes.size());
      out_.meshes.push_back(std::move(mesh));
    }
    mesh_map_[gi] = id;
    return id;
  }

  /// An optional vertex attribute: one element per vertex of the primitive, or fail.
  std::vector<float> attribute(const tinygltf::Primitive& p, const std::string& f, const char* name, size_t nv,
                               int ncomp, int ncomp_alt = 0, int* got = nullptr) {
    const auto it = p.attributes.find(name);
    if (it == p.attributes.end()) return {};
    const std::string field = f + ".attributes." + name;
    if (reader_.count(it->second, field) != nv)
      fail(field, "has " + std::to_string(reader_.count(it->second, field)) + " elements for " + std::to_string(nv) +
                      " vertices");
    return reader_.floats(it->second, field, ncomp, ncomp_alt, got);
  }

  /// Appends one primitive's values of an optional attribute: a mesh keeps an
  /// array only once some primitive has the attribute, earlier and later
  /// vertices without it hold `fill`.
  template <typename T, typename Make>
  static void put_attribute(std::vector<T>& dst, size_t base, size_t nv, bool present, const T& fill, Make&& make) {
    if (!present && dst.empty()) return;
    if (dst.size() < base) dst.resize(base, fill);
    dst.reserve(base + nv);
    for (size_t i = 0; i < nv; ++i) dst.push_back(present ? make(i) : fill);
  }

  void primitive(int mi, int pi, const tinygltf::Primitive& p, Mesh& mesh) {
    const std::string f = idx("meshes", mi) + "." + idx("primitives", pi);
    if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != TINYGLTF_MODE_TRIANGLE_STRIP && p.mode != TINYGLTF_MODE_TRIANGLE_FAN && p.mode != -1) {
      warn(f + ": primitive mode " + std::to_string(p.mode) + " (points or lines) ignored");
      return;
    }
    auto pos_it = p.attributes.find("POSITION");
    if (pos_it == p.attributes.end()) fail(f + ".attributes", "POSITION is required");
    if (!p.targets.empty()) warn(f + ": morph targets ignored (rendered in the base shape)");
    const std::string posf = f + ".attributes.POSITION";
    if (reader_.component_type(pos_it->second, posf) != TINYGLTF_COMPONENT_TYPE_FLOAT)
      fail(idx("accessors", pos_it->second) + ".componentType", "POSITION must be FLOAT (5126)");
    // Primitives of a mesh with the same vertex accessors share one copy of
    // the vertices: a large accessor used by many primitives is read once.
    VertexKey key{pos_it->second, -1, -1, -1, -1, -1};
    for (size_t k = 1; k < key.size(); ++k) {
      const auto it = p.attributes.find(kVertexAttributes[k]);
      if (it != p.attributes.end()) key[k] = it->second;
    }
    auto [shared, fresh] = vertex_sets_.try_emplace(key);
    if (fresh) shared->second = vertices(p, f, key, mesh);
    const VertexSet vs = shared->second;
    const size_t nv = vs.count;
    const size_t base = vs.base;

    {
      if (p.indices >= 0) reader_.check_range(p.indices, f + ".indices");
      const size_t n = p.indices >= 0 ? reader_.count(p.indices, f + ".indices") : nv;
      // The index array read, and at most a triangle (indices, material) per index.
      budget_.charge(uint64_t(n) * 4 + uint64_t(n) * (sizeof(uvec3) + sizeof(uint32_t)),
                     p.indices >= 0 ? f + ".indices" : f,
                     p.indices >= 0 ? idx("accessors", p.indices) + ", " + std::to_string(n) + " elements"
                                    : std::to_string(n) + " vertices without indices");
    }
    std::vector<uint32_t> ind;
    if (p.indices >= 0) {
      ind = reader_.indices(p.indices, f + ".indices");
      for (size_t i = 0; i < ind.size(); ++i) {
        if (ind[i] >= nv)
          fail(f + ".indices", "index " + std::to_string(ind[i]) + " at position " + std::to_string(i) +
                                   " out of range (" + std::to_string(nv) + " vertices)");
      }
    } else {
      ind.resize(nv);
      for (size_t i = 0; i < nv; ++i) ind[i] = uint32_t(i);
    }

    const uint32_t mat = materials_.material(p.material);
    const bool vertex_alpha = vs.vertex_alpha;
    if (materials_.fully_transparent(mat, vertex_alpha)) return;  // alpha below the cutoff everywhere: invisible
    if (materials_.needs_alpha_test(mat, vertex_alpha)) mesh.alpha_masked = true;
    {
      const Material& m = out_.materials[mat];
      for (const TextureSlot* ts : {&m.base_color_tex, &m.metallic_roughness_tex, &m.emissive_tex, &m.normal_tex}) {
        if (ts->used() && !vs.has_uv[ts->texcoord == 0 ? 0 : 1])
          warn(f + ": its material samples TEXCOORD_" + std::to_string(ts->texcoord) +
               ", which the primitive lacks: sampled at (0, 0)");
      }
    }
    const uint32_t b = uint32_t(base);
    auto emit = [&](uint32_t i0, uint32_t i1, uint32_t i2) {
      const vec3& p0 = mesh.positions[b + i0];
      const vec3& p1 = mesh.positions[b + i1];
      const vec3& p2 = mesh.positions[b + i2];
      // Zero-area, collinear, repeated-vertex and NaN/Inf triangles never reach
      // the BVH. The cross product is taken in double: exactly zero only when
      // the triangle is (FMA contraction of a float one is not).
      if (!is_finite(p0) || !is_finite(p1) || !is_finite(p2) || triangle_cross(p0, p1, p2) == dvec3(0.0)) {
        out_.dropped_triangles++;
        return;
      }
      mesh.triangles.emplace_back(b + i0, b + i1, b + i2);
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

  /// The attribute accessors of a primitive's vertices, in VertexKey order.
  static constexpr std::array<const char*, 6> kVertexAttributes = {"POSITION", "NORMAL", "TANGENT", "TEXCOORD_0", "TEXCOORD_1", "COLOR_0"};
  using VertexKey = std::array<int, 6>;  ///< accessor per kVertexAttributes entry, −1: absent
  /// Where a primitive's vertices sit in its mesh, and what they carry.
  struct VertexSet {
    size_t base = 0, count = 0;
    bool has_uv[2] = {false, false};
    bool vertex_alpha = false;  ///< COLOR_0 with four components
  };

  /// Appends the vertices of `key`'s accessors to `mesh`, charged first: per
  /// element, the floats read (at most four) and the mesh's copy.
  VertexSet vertices(const tinygltf::Primitive& p, const std::string& f, const VertexKey& key, Mesh& mesh) {
    static constexpr uint64_t kStored[6] = {sizeof(vec3), sizeof(vec3), sizeof(vec4), sizeof(vec2), sizeof(vec2), sizeof(vec4)};
    const std::string posf = f + ".attributes.POSITION";
    for (size_t k = 0; k < key.size(); ++k) {
      if (key[k] < 0) continue;
      const std::string field = f + ".attributes." + kVertexAttributes[k];
      reader_.check_range(key[k], field);
      const uint64_t n = reader_.count(key[k], field);
      budget_.charge(n * (4 * sizeof(float) + kStored[k]), field,
                     idx("accessors", key[k]) + ", " + std::to_string(n) + " elements");
    }
    const std::vector<float> pos = reader_.floats(key[0], posf, 3);
    const size_t nv = pos.size() / 3;
    const size_t base = mesh.positions.size();
    if (base + nv > 0xffffffffull) fail(posf, "too many vertices in one mesh");

    const std::vector<float> nrm = attribute(p, f, "NORMAL", nv, 3);
    const std::vector<float> tan = attribute(p, f, "TANGENT", nv, 4);
    const std::vector<float> uv0 = attribute(p, f, "TEXCOORD_0", nv, 2);
    const std::vector<float> uv1 = attribute(p, f, "TEXCOORD_1", nv, 2);
    int color_comp = 4;
    const std::vector<float> col = attribute(p, f, "COLOR_0", nv, 4, 3, &color_comp);

    mesh.positions.reserve(base + nv);
    for (size_t i = 0; i < nv; ++i) mesh.positions.emplace_back(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    // Unusable normals (zero, NaN) become 0: that vertex shades flat, never NaN.
    put_attribute(mesh.normals, base, nv, !nrm.empty(), vec3(0.0f), [&](size_t i) {
      const vec3 n(nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]);
      const float len = glm::length(n);
      return (std::isfinite(len) && len > 1e-12f) ? n / len : vec3(0.0f);
    });
    put_attribute(mesh.tangents, base, nv, !tan.empty(), vec4(0.0f), [&](size_t i) {
      const vec3 t(tan[4 * i], tan[4 * i + 1], tan[4 * i + 2]);
      const float len = glm::length(t);
      if (!(std::isfinite(len) && len > 1e-12f)) return vec4(0.0f);
      return vec4(t / len, tan[4 * i + 3] < 0.0f ? -1.0f : 1.0f);
    });
    auto uv_of = [](const std::vector<float>& uv) {
      return [&uv](size_t i) {
        const vec2 t(uv[2 * i], uv[2 * i + 1]);
        return (std::isfinite(t.x) && std::isfinite(t.y)) ? t : vec2(0.0f);
      };
    };
    put_attribute(mesh.uv[0], base, nv, !uv0.empty(), vec2(0.0f), uv_of(uv0));
    put_attribute(mesh.uv[1], base, nv, !uv1.empty(), vec2(0.0f), uv_of(uv1));
    put_attribute(mesh.colors, base, nv, !col.empty(), vec4(1.0f), [&](size_t i) {
      const size_t c = size_t(color_comp);
      vec4 v(col[c * i], col[c * i + 1], col[c * i + 2], c == 4 ? col[c * i + 3] : 1.0f);
      for (int k = 0; k < 4; ++k) v[k] = std::isfinite(v[k]) ? std::max(v[k], 0.0f) : 1.0f;
      return v;
    });
    for (const auto& [attr, a] : p.attributes) {
      (void)a;
      if (attr.rfind("JOINTS_", 0) == 0 || attr.rfind("WEIGHTS_", 0) == 0) warn(f + ": skinning attributes ignored (rendered in the bind pose)");
    }

    VertexSet vs;
    vs.base = base;
    vs.count = nv;
    vs.has_uv[0] = !uv0.empty();
    vs.has_uv[1] = !uv1.empty();
    vs.vertex_alpha = !col.empty() && color_comp == 4;
    return vs;
  }

  /// Attribute arrays end where the positions do, even when the mesh's last
  /// primitives lack an attribute an earlier one had.
  static void finish_attributes(Mesh& mesh) {
    const size_t n = mesh.positions.size();
    if (!mesh.normals.empty()) mesh.normals.resize(n, vec3(0.0f));
    if (!mesh.tangents.empty()) mesh.tangents.resize(n, vec4(0.0f));
    for (auto& uv : mesh.uv)
      if (!uv.empty()) uv.resize(n, vec2(0.0f));
    if (!mesh.colors.empty()) mesh.colors.resize(n, vec4(1.0f));
  }

  const tinygltf::Model& m_;
  std::string name_;
  gltf::AccessorReader reader_{m_, name_};
  LoadOptions opt_;
  ImageFileReader read_image_;
  Scene out_;
  bool decode_textures_;
  SceneBudget budget_{opt_.max_scene_bytes, name_};
  uint64_t nodes_visited_ = 0;
  std::map<int, int> mesh_map_;
  std::map<VertexKey, VertexSet> vertex_sets_;  ///< of the mesh being converted
  gltf::MaterialConverter materials_{m_, name_, opt_, out_, budget_, decode_textures_, [this](const std::string& w) { warn(w); }, read_image_};
  std::set<int> on_path_;
  struct PendingInstance {
    uint32_t mesh;
    dmat4 world;
    std::string name;
  };
  std::vector<PendingInstance> pending_;
  std::vector<dmat4> camera_worlds_;  ///< cameras' rigid transforms in the file's coordinates, rebased with the instances
  std::vector<dvec3> light_positions_;  ///< punctual lights' positions in the file's coordinates
  std::map<std::string, int> warn_counts_;
};

}  // namespace

Scene gltf_to_scene(const tinygltf::Model& model, const std::string& name, const LoadOptions& opt,
                    const ImageFileReader& read_image) {
  return Converter(model, name, opt, read_image, true).run();
}

SceneCost check_gltf_model(const tinygltf::Model& model, const std::string& name, const LoadOptions& opt,
                           const ImageFileReader& read_image) {
  Converter c(model, name, opt, read_image, false);
  (void)c.run();
  return {c.bytes_charged()};
}

}  // namespace tessera
