#pragma once
/// Scenes for the stability cases: closed and open test meshes built in code,
/// and variants of the bundled cornell-bunny that go through the real glTF
/// loader (as a GLB held in memory), so placement transforms are composed and
/// degenerate input is dropped exactly as for a user's file.
#include "io/gltf_loader.h"
#include "core/math.h"
#include "scene/scene.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace tessera::stability {

/// A subdivided icosahedron projected onto a sphere: closed, every edge
/// shared by exactly two triangles through the same vertex indices, front
/// faces (counter-clockwise) pointing outwards. 20·4^subdivisions triangles.
[[nodiscard]] Mesh icosphere(int subdivisions, float radius, vec3 center = vec3(0.0f));

/// An n × n grid of quads (two triangles each) in the xy plane with small
/// pseudo-random heights: vertex (i, j) at origin + (i·step, j·step, h).
/// Index of vertex (i, j) is j·(n+1) + i; front faces point to +z.
[[nodiscard]] Mesh height_grid(int n, float step, vec3 origin, float height_amplitude, uint64_t seed);

/// A scene of the given meshes, one identity instance each, material 0
/// (white, or `albedo` / `emission` when given) and a perspective camera at
/// the origin looking down −z.
[[nodiscard]] Scene scene_of(std::vector<Mesh> meshes, vec3 albedo = vec3(0.8f), vec3 emission = vec3(0.0f));

/// A closed box [-1,1]^3 whose walls face inwards, all of one material; camera at the centre.
[[nodiscard]] Scene furnace_box(float albedo, float emission);

/// The bundled cornell-bunny as a glTF document whose buffer is the GLB's
/// binary chunk (`bin`), ready to be edited and loaded with load_glb().
struct GltfDocument {
  nlohmann::json json;
  std::vector<uint8_t> bin;

  /// Appends a float32 VEC3 position accessor and a uint32 index accessor,
  /// then a mesh of one triangle primitive and a root node instancing it.
  void add_mesh(const std::vector<vec3>& positions, const std::vector<uint32_t>& indices, int material,
                const std::string& name);
  /// Puts every root node of the default scene under a new root with this
  /// column-major matrix (JSON numbers keep it in double).
  void wrap_roots(const dmat4& matrix);
  /// Loads the document through the real loader, as a GLB in memory.
  [[nodiscard]] Scene load(const LoadOptions& opt = {}) const;
};

/// Reads scenes/cornell-bunny.gltf and its buffer from `scene_dir`.
[[nodiscard]] GltfDocument cornell_bunny_document(const std::string& scene_dir);
/// cornell_bunny_document(scene_dir).load(opt)
[[nodiscard]] Scene cornell_bunny(const std::string& scene_dir, const LoadOptions& opt = {});
/// Index of the instance called `name`, or −1.
[[nodiscard]] int instance_named(const Scene& scene, const std::string& name);

/// Index of the first instance whose mesh has an emissive triangle, or −1.
[[nodiscard]] int light_instance(const Scene& scene);

/// Shrinks the mesh of instance `inst` about its centroid by `factor` (linear)
/// and multiplies its emission by 1/factor², so its power stays the same.
void shrink_light(Scene& scene, int inst, float factor);

/// Places the camera (an orthographic one when `ortho_ymag` > 0) at `eye`,
/// rotated by `tilt_x` then `tilt_y` radians from looking down −z.
void set_camera(Scene& scene, vec3 eye, float tilt_x, float tilt_y, float ortho_ymag = 0.0f, float yfov = 0.0f);

}  // namespace tessera::stability
