#pragma once
/// Scenes written by the tests themselves: a small glTF builder that emits a
/// complete glTF JSON with data: URI buffers (so loading it exercises the real
/// loader), plus paths to the bundled scenes.
#include "render/film.h"
#include "io/gltf_loader.h"
#include "core/math.h"
#include "scene/scene.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace tessera::test {

class GltfBuilder;
/// A closed box mesh over [lo, hi] of one material, faces outward; returns the mesh index.
int box_mesh(GltfBuilder& b, vec3 lo, vec3 hi, int material);

/// The repository root (for scenes/ and scenes/refs/).
std::string source_path(const std::string& rel);

/// One primitive with optional vertex attributes (empty = absent).
struct PrimitiveSpec {
  std::vector<vec3> positions;
  std::vector<uint32_t> indices;  ///< empty: non-indexed
  int material = -1;
  int mode = 4;
  std::vector<vec3> normals;
  std::vector<vec4> tangents;
  std::vector<vec2> uv0, uv1;
  std::vector<vec4> colors;  ///< written as VEC4 float
};

/// Where an image's encoded bytes go in the document.
enum class ImageStore { DataUri, BufferView };

class GltfBuilder {
 public:
  /// Adds a material; returns its index.
  int material(vec3 base_color, vec3 emission = vec3(0.0f), const std::string& name = {});
  /// Adds a material given as a raw glTF material object; returns its index.
  int material_json(const nlohmann::json& m);
  /// Adds a mesh of one triangle primitive; returns its index.
  int mesh(const std::vector<vec3>& positions, const std::vector<uint32_t>& indices, int material);
  /// Adds a mesh of one or more primitives with attributes; returns its index.
  int mesh(const std::vector<PrimitiveSpec>& primitives);
  /// Adds an image from encoded bytes (PNG, JPEG, or anything a test wants to feed the decoder).
  int image(const std::vector<uint8_t>& encoded, const std::string& mime = "image/png",
            ImageStore where = ImageStore::DataUri);
  /// Adds an image referenced by a URI (a file beside the written scene).
  int image_uri(const std::string& uri);
  /// Adds a sampler (GL enums: 10497 repeat, 33071 clamp, 33648 mirror; mag 9728 nearest, 9729 linear).
  int sampler(int wrap_s = 10497, int wrap_t = 10497, int mag_filter = -1);
  /// Adds a texture of `image` with `sampler` (−1: glTF's default sampler).
  int texture(int image, int sampler = -1);
  /// Adds a KHR_lights_punctual light (a raw light object) on a new root node.
  int light(const nlohmann::json& light, const mat4& to_world = mat4(1.0f));
  /// Names an extension in extensionsUsed (and extensionsRequired when `required`).
  void use_extension(const std::string& name, bool required = false);
  /// Groups root nodes into an additional scene (scene 0 holds every root node by default).
  int scene(const std::vector<int>& nodes);
  /// Makes `child` a child of `parent` (it stops being a root of scene 0).
  void parent(int parent, int child);
  /// Adds a root node instancing `mesh` under a column-major matrix; returns its index.
  int node(int mesh, const mat4& to_world = mat4(1.0f), const std::string& name = {});
  /// A perspective camera node at `to_world` (looks down its −z).
  void perspective_camera(const mat4& to_world, float yfov_radians);
  void orthographic_camera(const mat4& to_world, float xmag, float ymag);

  /// The glTF document; the extra hook lets a test corrupt it on purpose.
  [[nodiscard]] nlohmann::json json() const;
  [[nodiscard]] std::string text() const { return json().dump(); }
  [[nodiscard]] Scene load(const LoadOptions& opt = {}) const;
  /// The same document as GLB bytes (JSON chunk + BIN chunk, buffer 0 in the BIN chunk).
  [[nodiscard]] std::vector<uint8_t> glb() const;
  /// Writes the document to `path` (a .gltf file; buffers stay data: URIs).
  void write(const std::string& path) const;

 private:
  [[nodiscard]] nlohmann::json document(std::vector<uint8_t>& bin) const;
  struct ImageData {
    std::vector<uint8_t> bytes;
    std::string mime;
    ImageStore where = ImageStore::DataUri;
    std::string uri;  ///< external file when non-empty
  };
  std::vector<std::vector<PrimitiveSpec>> meshes_;
  std::vector<ImageData> images_;
  nlohmann::json materials_ = nlohmann::json::array();
  nlohmann::json nodes_ = nlohmann::json::array();
  nlohmann::json cameras_ = nlohmann::json::array();
  nlohmann::json samplers_ = nlohmann::json::array();
  nlohmann::json textures_ = nlohmann::json::array();
  nlohmann::json lights_ = nlohmann::json::array();
  nlohmann::json extra_scenes_ = nlohmann::json::array();
  std::vector<std::string> extensions_used_{"KHR_materials_emissive_strength"};
  std::vector<std::string> extensions_required_;
  std::vector<bool> is_child_;
};

/// PNG bytes of an 8-bit image with 1–4 channels (straight alpha), row-major from the top.
std::vector<uint8_t> encode_png(int width, int height, int channels, const std::vector<uint8_t>& pixels);
/// A JPEG (quality 100) of an 8-bit RGB image.
std::vector<uint8_t> encode_jpeg(int width, int height, const std::vector<uint8_t>& rgb);
/// A 16-bit PNG of one grey channel.
std::vector<uint8_t> encode_png16(int width, int height, const std::vector<uint16_t>& grey);
/// Mean of `fn(pixel)` over the film's pixel means, and the standard error of that mean.
struct FilmMean {
  dvec3 mean{0.0};
  dvec3 stderr_{0.0};
};
FilmMean film_mean(const Film& film);

/// An axis-aligned box [-1,1]^3 whose six walls face inwards, all of one
/// material, for furnace tests. Camera inside at the centre.
GltfBuilder furnace_box(vec3 albedo, vec3 emission);

/// Base64 of raw bytes (for data: URIs and GLB bodies): server/base64.h's encoder.
std::string base64(const void* data, size_t size);

}  // namespace tessera::test
