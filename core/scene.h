#pragma once
/// A loaded scene: meshes (object space), their instances, materials and the
/// textures they use, punctual lights, the camera, and what the loader found
/// but could not honour (warnings).
#include "camera.h"
#include "instance.h"
#include "material.h"
#include "mesh.h"
#include "punctual_lights.h"
#include "texture.h"

#include <string>
#include <vector>

namespace tessera {

struct Scene {
  std::vector<Mesh> meshes;
  std::vector<Instance> instances;
  std::vector<Material> materials;
  std::vector<TextureImage> textures;        ///< the scene's texture cache: decoded images its materials use
  std::vector<PunctualLight> punctual_lights;  ///< KHR_lights_punctual, world space
  Camera camera;
  bool has_camera = false;
  std::vector<std::string> warnings;
  uint64_t dropped_triangles = 0;  ///< degenerate or non-finite triangles removed at load

  [[nodiscard]] AABB world_bounds() const {
    AABB b;
    for (const Instance& i : instances) b.extend(i.world_bounds);
    return b;
  }
  [[nodiscard]] uint64_t instanced_triangle_count() const {
    uint64_t n = 0;
    for (const Instance& i : instances) n += meshes[i.mesh].triangle_count();
    return n;
  }
  [[nodiscard]] size_t texture_bytes() const {
    size_t n = 0;
    for (const TextureImage& t : textures) n += t.memory_bytes();
    return n;
  }
  /// Adds an instance of `mesh` under `to_world`, filling the derived fields.
  void add_instance(uint32_t mesh, const mat4& to_world, std::string name = {});
};

}  // namespace tessera
