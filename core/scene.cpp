#include "scene.h"

namespace tessera {

void Scene::add_instance(uint32_t mesh, const mat4& to_world, std::string name) {
  Instance inst;
  inst.mesh = mesh;
  inst.to_world = to_world;
  inst.identity = to_world == mat4(1.0f);
  inst.to_object = glm::inverse(to_world);
  inst.normal_to_world = glm::transpose(glm::inverse(mat3(to_world)));
  inst.world_bounds = meshes[mesh].bounds().transformed(to_world);
  inst.name = std::move(name);
  instances.push_back(std::move(inst));
}

}  // namespace tessera
