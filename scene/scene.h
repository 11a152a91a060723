#pragma once
/// A loaded scene: meshes (object space), their instances, materials and the
/// textures they use, punctual lights, the cameras, and what the loader found
/// but could not honour (warnings).
#include "scene/camera.h"
#include "scene/instance.h"
#include "scene/material.h"
#include "scene/mesh.h"
#include "scene/punctual_light.h"
#include "scene/texture.h"

#include <string>
#include <vector>

namespace tessera {

struct Scene {
  std::vector<Mesh> meshes;
  std::vector<Instance> instances;
  std::vector<Material> materials;
  std::vector<TextureImage> textures;        ///< the scene's texture cache: decoded images its materials use
  std::vector<PunctualLight> punctual_lights;  ///< KHR_lights_punctual, world space
  /// Every camera of the rendered glTF scene in node order (depth first, as
  /// the scene's roots list them); which one a render uses, or a framing view
  /// when there is none, is chosen by resolve_camera (render/camera_choice.h).
  std::vector<Camera> cameras;
  std::vector<std::string> warnings;
  uint64_t dropped_triangles = 0;  ///< degenerate or non-finite triangles removed at load
  /// Where the scene's world origin lies in the file's coordinates: the loader
  /// moves it to the centre of a scene far from the file's origin (see
  /// LoadOptions::rebase), so float precision follows the scene's size.
  dvec3 origin_in_file{0.0};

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
  /// Adds an instance of `mesh` under `to_world`, filling the derived fields:
  /// the inverse and normal matrices are computed in double before rounding,
  /// and the world box is rounded outwards so it always contains the mesh.
  void add_instance(uint32_t mesh, const dmat4& to_world, std::string name = {});
  void add_instance(uint32_t mesh, const mat4& to_world, std::string name = {}) {
    add_instance(mesh, dmat4(to_world), std::move(name));
  }
};

}  // namespace tessera
