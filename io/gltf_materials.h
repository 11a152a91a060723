#pragma once
/// glTF materials, textures and images into Scene materials and the scene's
/// texture cache. Lazy: a material is converted when a primitive of the
/// rendered scene first uses it, and an image is decoded (OpenImageIO, from
/// memory) when such a material first references it, so unused materials,
/// textures and images cost nothing. Every property Tessera cannot honour
/// becomes a warning naming it; invalid indices and values throw InputError.
#include "io/gltf_loader.h"
#include "io/scene_budget.h"
#include "scene/scene.h"

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
class Value;
struct Material;
}

namespace tessera::gltf {

/// The material extensions Tessera reads (their factors; the layer
/// extensions' textures are warned about); any other is warned about.
[[nodiscard]] bool known_material_extension(const std::string& e);

class MaterialConverter {
 public:
  using WarnFn = std::function<void(const std::string&)>;
  using ReadFn = std::function<std::string(const std::string& uri, std::vector<uint8_t>& out)>;
  /// `read` fetches an image file by URI ("" on success, else why not); empty: no file access.
  /// Each image is charged to `budget` as its header says before it is decoded;
  /// `decode` false (a check) keeps the size and decodes no pixel.
  MaterialConverter(const tinygltf::Model& m, std::string name, const LoadOptions& opt, Scene& out, SceneBudget& budget,
                    bool decode, WarnFn warn, ReadFn read = {});

  /// Scene material index for glTF material `gi` (−1: glTF's default material).
  [[nodiscard]] uint32_t material(int gi);

  /// Whether a primitive with material `id` needs the per-hit alpha test
  /// (alphaMode MASK with a base colour texture or per-vertex alpha), and
  /// whether it is invisible everywhere (a constant alpha below the cutoff).
  [[nodiscard]] bool needs_alpha_test(uint32_t id, bool vertex_alpha) const;
  [[nodiscard]] bool fully_transparent(uint32_t id, bool vertex_alpha) const;

 private:
  [[noreturn]] void fail(const std::string& field, const std::string& msg) const;
  Material convert(const tinygltf::Material& g, const std::string& f);
  /// A texture reference (index, texCoord, extensions); an unusable one warns and stays unused.
  TextureSlot slot(int index, int texcoord, const std::map<std::string, tinygltf::Value>& ext, bool srgb,
                   const std::string& field);
  /// Scene texture index of glTF image `ii`, decoding it on first use; −1 when it cannot be.
  int32_t image(int ii, const std::string& field);

  const tinygltf::Model& m_;
  std::string name_;
  LoadOptions opt_;
  Scene& out_;
  SceneBudget& budget_;
  bool decode_;
  WarnFn warn_;
  ReadFn read_;
  std::map<int, uint32_t> material_map_;
  std::map<int, int32_t> image_map_;
  int default_material_ = -1;
  uint64_t texture_bytes_ = 0;
};

}  // namespace tessera::gltf
