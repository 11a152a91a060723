#pragma once
/// The shading frame at a hit, built only from what the render path's
/// feature set includes: a flat path uses the geometric normal and never
/// reads a vertex attribute; others interpolate normals, UVs, colours and
/// apply normal maps.
///
/// Two normals are kept apart:
///  - ng, the geometric normal turned to wo's side, decides which side of the
///    surface a direction is on: rays leave along it and a direction the
///    BSDF puts on the wrong geometric side is discarded (no light leaks
///    through a smooth-shaded silhouette);
///  - n, the shading normal (interpolated, normal-mapped), frames the BSDF.
///    It is first turned to the geometric front face (files with inward
///    normals), then to wo's side, then bent towards ng when wo grazes it
///    (as Falcor's adjustShadingNormal), so wo always lies above it.
#include "scene/material.h"
#include "scene/feature_set.h"
#include "scene/scene.h"
#include "accel/surface_hit.h"
#include "shading/surface_interaction.h"
#include "scene/texture.h"

namespace tessera {

struct ShadingPoint {
  vec3 ng{0.0f, 0.0f, 1.0f};  ///< unit geometric normal on wo's side
  vec3 n{0.0f, 0.0f, 1.0f};   ///< unit shading normal on wo's side
  vec3 t{1.0f, 0.0f, 0.0f}, b{0.0f, 1.0f, 0.0f};  ///< completes n to an orthonormal frame
  bool front = true;          ///< wo is on the front (counter-clockwise) face
  vec2 uv[2] = {vec2(0.0f), vec2(0.0f)};
  vec4 color{1.0f};           ///< COLOR_0

  [[nodiscard]] vec3 to_local(const vec3& w) const { return vec3(glm::dot(w, t), glm::dot(w, b), glm::dot(w, n)); }
  [[nodiscard]] vec3 to_world(const vec3& l) const { return l.x * t + l.y * b + l.z * n; }
};

namespace shading_detail {

inline bool normalize_safe(vec3& v) {
  const float len2 = glm::dot(v, v);
  if (!(len2 > 1e-30f) || !std::isfinite(len2)) return false;
  v *= 1.0f / std::sqrt(len2);
  return true;
}

/// Object-space tangent and bitangent of triangle `prim` at the hit, for
/// the normal texture's UV set: from TANGENT when the file has it, else from
/// the triangle's UV derivatives (T = ∂p/∂u, bitangent sign so that +Y of the
/// normal map is −∂p/∂v, glTF's image-up). False when neither is usable.
inline bool tangent_frame(const Mesh& mesh, uvec3 v, float b0, float b1, float b2, int uv_set, const vec3& n_obj,
                          vec3& t_obj, vec3& bt_obj) {
  if (!mesh.tangents.empty()) {
    const vec4& t0 = mesh.tangents[v.x];
    vec3 t = b0 * vec3(t0) + b1 * vec3(mesh.tangents[v.y]) + b2 * vec3(mesh.tangents[v.z]);
    t -= glm::dot(t, n_obj) * n_obj;
    if (normalize_safe(t)) {
      t_obj = t;
      bt_obj = (t0.w < 0.0f ? -1.0f : 1.0f) * glm::cross(n_obj, t);
      return true;
    }
  }
  const std::vector<vec2>& uv = mesh.uv[uv_set];
  const vec2 duv1 = uv[v.y] - uv[v.x], duv2 = uv[v.z] - uv[v.x];
  const vec3 dp1 = mesh.positions[v.y] - mesh.positions[v.x], dp2 = mesh.positions[v.z] - mesh.positions[v.x];
  const float det = duv1.x * duv2.y - duv1.y * duv2.x;
  if (!(std::abs(det) > 1e-20f)) return false;
  const float inv = 1.0f / det;
  const vec3 dpdu = (duv2.y * dp1 - duv1.y * dp2) * inv;
  const vec3 dpdv = (duv1.x * dp2 - duv2.x * dp1) * inv;
  vec3 t = dpdu - glm::dot(dpdu, n_obj) * n_obj;
  if (!normalize_safe(t)) return false;
  const vec3 c = glm::cross(n_obj, t);
  t_obj = t;
  bt_obj = glm::dot(c, -dpdv) < 0.0f ? -c : c;
  return true;
}

}  // namespace shading_detail

template <FeatureSet F>
[[nodiscard]] inline ShadingPoint make_shading_point(const Scene& scene, const Mesh& mesh, const Instance& inst,
                                                     const SurfaceHit& hit, const SurfaceInteraction& si,
                                                     const vec3& wo, const Material& mat) {
  using namespace shading_detail;
  (void)scene;
  (void)mat;
  ShadingPoint sp;
  sp.front = glm::dot(si.ng, wo) >= 0.0f;
  sp.ng = sp.front ? si.ng : -si.ng;
  vec3 n = si.ng;  // front-face orientation until the end
  [[maybe_unused]] const uvec3 v = mesh.triangles[hit.prim];
  [[maybe_unused]] const float b0 = 1.0f - hit.b1 - hit.b2;
  [[maybe_unused]] const float b1 = hit.b1, b2 = hit.b2;

  if constexpr ((F & (feat::kTextures | feat::kNormalMaps)) != 0) {
    for (int k = 0; k < 2; ++k) {
      const std::vector<vec2>& uv = mesh.uv[k];
      if (!uv.empty()) sp.uv[k] = b0 * uv[v.x] + b1 * uv[v.y] + b2 * uv[v.z];
    }
  }
  if constexpr ((F & feat::kVertexColors) != 0) {
    if (mesh.has_colors()) sp.color = b0 * mesh.colors[v.x] + b1 * mesh.colors[v.y] + b2 * mesh.colors[v.z];
  }
  [[maybe_unused]] vec3 n_obj(0.0f);  // interpolated object-space normal, front-facing
  [[maybe_unused]] bool smooth = false;
  if constexpr ((F & feat::kShadingNormals) != 0) {
    if (mesh.has_normals()) {
      n_obj = b0 * mesh.normals[v.x] + b1 * mesh.normals[v.y] + b2 * mesh.normals[v.z];
      vec3 ns = inst.identity ? n_obj : inst.normal_to_world * n_obj;
      if (normalize_safe(ns)) {  // zero-length (flat vertices, opposite normals): keep ng
        if (glm::dot(ns, si.ng) < 0.0f) {
          ns = -ns;
          n_obj = -n_obj;
        }
        n = ns;
        smooth = true;
      }
    }
  }
  if constexpr ((F & feat::kNormalMaps) != 0) {
    const TextureSlot& slot = mat.normal_tex;
    if (slot.used() && !mesh.uv[slot.texcoord].empty()) {
      const mat3 m3(inst.to_world);
      // Tangent space is built in object space around the object normal.
      vec3 nb = smooth ? n_obj : (inst.identity ? si.ng : glm::cross(mesh.positions[v.y] - mesh.positions[v.x],
                                                                         mesh.positions[v.z] - mesh.positions[v.x]));
      vec3 t_obj, bt_obj;
      if (normalize_safe(nb) && tangent_frame(mesh, v, b0, b1, b2, slot.texcoord, nb, t_obj, bt_obj)) {
        vec3 tw = inst.identity ? t_obj : m3 * t_obj;
        const vec3 bw_dir = inst.identity ? bt_obj : m3 * bt_obj;
        tw -= glm::dot(tw, n) * n;
        if (normalize_safe(tw)) {
          vec3 bw = glm::cross(n, tw);
          if (glm::dot(bw, bw_dir) < 0.0f) bw = -bw;
          const vec4 tex = sample_texture(scene.textures[size_t(slot.image)], slot, slot.transform(sp.uv[slot.texcoord]));
          const vec3 nt = (2.0f * vec3(tex) - vec3(1.0f)) * vec3(mat.normal_scale, mat.normal_scale, 1.0f);
          vec3 nm = nt.x * tw + nt.y * bw + nt.z * n;
          if (normalize_safe(nm)) n = nm;
        }
      }
    }
  }
  if (!sp.front) n = -n;
  if constexpr ((F & (feat::kShadingNormals | feat::kNormalMaps)) != 0) {
    // Keep wo above the shading hemisphere: blend towards ng at grazing angles.
    constexpr float kCosThreshold = 0.1f;
    const float c = glm::dot(wo, n);
    if (c < kCosThreshold) {
      const float t = glm::clamp(c / kCosThreshold, 0.0f, 1.0f);
      vec3 bent = glm::mix(sp.ng, n, t);
      n = normalize_safe(bent) ? bent : sp.ng;
    }
  }
  sp.n = n;
  make_onb(sp.n, sp.t, sp.b);
  return sp;
}

}  // namespace tessera
