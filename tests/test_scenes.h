#pragma once
/// Scenes written by the tests themselves: a small glTF builder that emits a
/// complete glTF JSON with data: URI buffers (so loading it exercises the real
/// loader), plus paths to the bundled scenes.
#include "gltf_loader.h"
#include "math.h"
#include "scene.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace tessera::test {

/// The repository root (for scenes/ and scenes/refs/).
std::string source_path(const std::string& rel);

class GltfBuilder {
 public:
  /// Adds a material; returns its index.
  int material(vec3 base_color, vec3 emission = vec3(0.0f), const std::string& name = {});
  /// Adds a mesh of one triangle primitive; returns its index.
  int mesh(const std::vector<vec3>& positions, const std::vector<uint32_t>& indices, int material);
  /// Adds a root node instancing `mesh` under a column-major matrix; returns its index.
  int node(int mesh, const mat4& to_world = mat4(1.0f), const std::string& name = {});
  /// A perspective camera node at `to_world` (looks down its −z).
  void perspective_camera(const mat4& to_world, float yfov_radians);
  void orthographic_camera(const mat4& to_world, float xmag, float ymag);

  /// The glTF document; the extra hook lets a test corrupt it on purpose.
  [[nodiscard]] nlohmann::json json() const;
  [[nodiscard]] std::string text() const { return json().dump(); }
  [[nodiscard]] Scene load(const LoadOptions& opt = {}) const;

 private:
  struct MeshData {
    std::vector<vec3> positions;
    std::vector<uint32_t> indices;
    int material;
  };
  std::vector<MeshData> meshes_;
  nlohmann::json materials_ = nlohmann::json::array();
  nlohmann::json nodes_ = nlohmann::json::array();
  nlohmann::json cameras_ = nlohmann::json::array();
};

/// An axis-aligned box [-1,1]^3 whose six walls face inwards, all of one
/// material, for furnace tests. Camera inside at the centre.
GltfBuilder furnace_box(vec3 albedo, vec3 emission);

/// Base64 of raw bytes (for data: URIs and GLB bodies).
std::string base64(const void* data, size_t size);

}  // namespace tessera::test
