#pragma once
/// The filters a geometric hit passes before it counts, at each level of
/// the accel: a policy per mesh (InstanceAccel's AlphaTest parameter), a
/// filter per BLAS hit and one per packet lane. The defaults accept every
/// hit and compile away; AlphaTest is the one real filter.
#include "accel/triangle_intersect.h"
#include "scene/scene.h"
#include "scene/texture.h"

#include <cstdint>

namespace tessera {

/// The default alpha-test policy: no mesh is alpha tested (compiled away).
/// The other policy (AlphaTest below) provides active(mesh) and
/// accept(mesh, prim, b1, b2); a hit on an active mesh counts only when
/// accept() says so, in closest- and any-hit queries alike.
struct NoAlphaTest {
  static constexpr bool active(uint32_t) { return false; }
  static constexpr bool accept(uint32_t, uint32_t, float, float) { return true; }
};

/// The default hit filter: every geometric hit counts (compiled away). A
/// filter is called as accept(prim, hit) after a triangle test succeeds; the
/// alpha test is the one other filter.
struct AcceptAllHits {
  constexpr bool operator()(uint32_t, const TriangleHit&) const { return true; }
};

/// The default lane filter: every geometric hit counts. A filter is called
/// as accept(lane, hit) for a lane the triangle test accepted, before the
/// hit is committed (the alpha test hooks in here).
struct AcceptAllLanes {
  constexpr bool operator()(int, const TriangleHit&) const { return true; }
};

/// alphaMode MASK: a hit on a masked mesh counts only where the base
/// colour's alpha (factor × COLOR_0 × texture) reaches alphaCutoff.
/// Closest-hit and any-hit queries both apply it, so masked-out parts
/// neither shade nor shadow. Only meshes flagged alpha_masked are tested;
/// every other mesh takes the unfiltered leaf loop.
struct AlphaTest {
  const Scene* scene = nullptr;

  [[nodiscard]] bool active(uint32_t mesh) const { return scene->meshes[mesh].alpha_masked; }

  [[nodiscard]] float alpha(uint32_t mesh, uint32_t prim, float b1, float b2) const {
    const Mesh& m = scene->meshes[mesh];
    const Material& mat = scene->materials[m.triangle_material[prim]];
    const uvec3 v = m.triangles[prim];
    const float b0 = 1.0f - b1 - b2;
    float a = mat.alpha;
    if (m.has_colors()) a *= b0 * m.colors[v.x].w + b1 * m.colors[v.y].w + b2 * m.colors[v.z].w;
    const TextureSlot& slot = mat.base_color_tex;
    if (slot.used()) {
      const std::vector<vec2>& uv = m.uv[slot.texcoord];
      const vec2 t = uv.empty() ? vec2(0.0f) : b0 * uv[v.x] + b1 * uv[v.y] + b2 * uv[v.z];
      a *= sample_texture(scene->textures[size_t(slot.image)], slot, slot.transform(t)).w;
    }
    return a;
  }

  [[nodiscard]] bool accept(uint32_t mesh, uint32_t prim, float b1, float b2) const {
    const Material& mat = scene->materials[scene->meshes[mesh].triangle_material[prim]];
    if (mat.alpha_mode != AlphaMode::Mask) return true;
    return alpha(mesh, prim, b1, b2) >= mat.alpha_cutoff;
  }
};

}  // namespace tessera
