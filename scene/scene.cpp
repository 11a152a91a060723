#include "scene/scene.h"

namespace tessera {

void Scene::add_instance(uint32_t mesh, const dmat4& to_world, std::string name) {
  Instance inst;
  inst.mesh = mesh;
  inst.to_world = mat4(to_world);
  inst.identity = to_world == dmat4(1.0);
  inst.to_object = mat4(glm::inverse(to_world));
  inst.normal_to_world = mat3(glm::transpose(glm::inverse(glm::dmat3(to_world))));
  // The mesh's box carried through the transform in double, then rounded
  // outwards: the float box always contains the float geometry.
  const AABB b = meshes[mesh].bounds();
  if (!b.empty()) {
    for (int i = 0; i < 8; ++i) {
      const dvec3 c((i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z);
      const vec3 w = vec3(dvec3(to_world * glm::dvec4(c, 1.0)));
      vec3 lo = w, hi = w;
      for (int k = 0; k < 3; ++k) {
        lo[k] = next_float_down(w[k]);
        hi[k] = next_float_up(w[k]);
      }
      inst.world_bounds.extend(lo);
      inst.world_bounds.extend(hi);
    }
  }
  inst.name = std::move(name);
  instances.push_back(std::move(inst));
}

}  // namespace tessera
