#pragma once
/// alphaMode MASK as a hit filter for the accel (accel.h's AlphaTest
/// parameter): a hit on a masked mesh counts only where the base colour's
/// alpha (factor × COLOR_0 × texture) reaches alphaCutoff. Closest-hit and
/// any-hit queries both apply it, so masked-out parts neither shade nor
/// shadow. Only meshes flagged alpha_masked are tested; every other mesh
/// takes the unfiltered leaf loop.
#include "scene.h"
#include "texture.h"

namespace tessera {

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
