#include "render/render_variants.h"

#include "accel/accel.h"
#include "lights/light_sampler.h"
#include "scene/scene.h"

#include <cmath>

namespace tessera {

SceneFeatures scene_features(const Scene& scene, const LightSampler& lights, const Accel& accel) {
  SceneFeatures out;
  FeatureSet f = 0;
  // Only what an instance reaches counts: unreferenced meshes and the
  // materials only they use cost nothing.
  std::vector<bool> mesh_used(scene.meshes.size(), false);
  bool transformed = false;
  for (const Instance& i : scene.instances) {
    mesh_used[i.mesh] = true;
    transformed = transformed || !i.identity;
  }
  std::vector<bool> mat_used(scene.materials.size(), false);
  size_t n_textured = 0, n_normal_mapped = 0, n_specular = 0, n_transmissive = 0, n_layered = 0;
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    if (!mesh_used[m]) continue;
    const Mesh& mesh = scene.meshes[m];
    if (mesh.has_normals()) f |= feat::kShadingNormals;
    if (mesh.has_colors()) f |= feat::kVertexColors;
    if (mesh.alpha_masked) f |= feat::kAlphaMask;
    for (uint32_t id : mesh.triangle_material) mat_used[id] = true;
  }
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    if (!mat_used[i]) continue;
    const Material& mat = scene.materials[i];
    if (mat.base_color_tex.used() || mat.metallic_roughness_tex.used() || mat.emissive_tex.used()) {
      f |= feat::kTextures;
      ++n_textured;
    }
    if (mat.normal_tex.used()) {
      f |= feat::kNormalMaps;
      ++n_normal_mapped;
    }
    if (!mat.lambert) {
      f |= feat::kSpecular;
      ++n_specular;
      if (mat.transmission > 0.0f && mat.metallic < 1.0f) {
        f |= feat::kTransmission;
        ++n_transmissive;
      }
      if (mat.layered()) {
        f |= feat::kLayers;
        ++n_layered;
      }
    }
  }
  if (lights.has_area()) f |= feat::kAreaLights;
  if (lights.has_punctual()) f |= feat::kDeltaLights;
  if (lights.has_environment()) f |= feat::kEnvironment;
  if (transformed) f |= feat::kInstancing;
  if (accel.info().tlas_used) f |= feat::kTlas;
  out.used = f;

  auto line = [&](FeatureSet bit, const std::string& yes, const std::string& no) {
    (f & bit ? out.used_names : out.left_out_names).push_back(std::string(feature_name(bit)) + ": " + (f & bit ? yes : no));
  };
  const auto n = [](size_t k, const char* what) { return std::to_string(k) + " " + what; };
  line(feat::kShadingNormals, "smooth shading from NORMAL", "no NORMAL attribute: flat shading, no normal interpolation");
  line(feat::kVertexColors, "COLOR_0 multiplies the base colour", "no COLOR_0 attribute");
  line(feat::kTextures, n(n_textured, "textured materials") + ", " + std::to_string(scene.textures.size()) + " images decoded",
       "no material uses a texture: no UVs interpolated, no texture cache touched");
  line(feat::kNormalMaps, n(n_normal_mapped, "materials with normalTexture"), "no normalTexture: no tangent frames");
  line(feat::kAlphaMask, "alphaMode MASK: alpha-tested hits on masked meshes",
       "no alpha-masked mesh: traversal never evaluates alpha");
  line(feat::kSpecular, n(n_specular, "metallic-roughness materials (GGX)"),
       "every material is Lambertian (metallic 0, roughness 1): GGX never evaluated");
  line(feat::kTransmission, n(n_transmissive, "transmissive materials"), "no KHR_materials_transmission");
  line(feat::kLayers, n(n_layered, "materials with KHR_materials_clearcoat or _sheen layers"),
       "no clearcoat or sheen: no layer over the base");
  line(feat::kAreaLights, std::to_string(lights.has_area() ? lights.area().size() : 0) + " emissive triangles sampled by NEE with MIS",
       "no emissive triangles");
  line(feat::kDeltaLights, std::to_string(lights.punctual().size()) + " KHR_lights_punctual lights sampled by NEE",
       "no punctual lights: no light-type branch in NEE");
  std::string env_line = "none: escaped rays carry nothing (config.environment)";
  if (lights.has_environment()) {
    const EnvironmentLight& env = lights.environment();
    env_line = env.is_uniform() ? "uniform radiance, NEE cosine-weighted"
                                : std::to_string(env.width()) + "x" + std::to_string(env.height()) +
                                      " lat-long map, importance-sampled";
    env_line += ", chosen for " + std::to_string(int(std::lround(100.0 * lights.p_environment()))) + "% of light samples";
  }
  line(feat::kEnvironment, env_line, env_line);
  line(feat::kInstancing, "some instances are transformed (rays enter their object space)",
       "every instance is untransformed: rays never transformed");
  return out;
}

}  // namespace tessera
