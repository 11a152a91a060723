#pragma once
/// What lights the rays that leave the scene: the validated JSON choice
/// (config key `environment`) and the light it makes for one scene.
///   "auto"   a uniform radiance of 1 when the scene has no light of its own
///            (no emissive triangle, no punctual light), with a warning; else none
///   "none"   black: escaped rays carry nothing
///   [r,g,b]  a uniform radiance
///   {"radiance": [r,g,b], "visible": true}
///   {"image": FILE, "strength": 1, "rotation_deg": 0, "visible": true}
///            an equirectangular map (lights/environment_light.h has its conventions)
/// `visible`: camera rays that miss see the environment; false leaves them
/// black (alpha 0) while it still lights the scene.
#include "core/image.h"
#include "lights/environment_light.h"

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace tessera {

struct EnvironmentSpec {
  enum class Kind { Auto, None, Uniform, Image };
  Kind kind = Kind::Auto;
  vec3 radiance{1.0f};  ///< Uniform
  /// Image: as given. The front end reads it (the CLI relative to the scene
  /// file's folder or absolute; the server inside the scene's folder, or a
  /// data: URI) and hands the decoded map to the render.
  std::string image;
  float strength = 1.0f;
  float rotation_deg = 0.0f;
  bool visible = true;

  bool operator==(const EnvironmentSpec&) const = default;
};

/// The radiance "auto" gives a scene without lights.
inline constexpr float kAutoEnvironmentRadiance = 1.0f;

/// Throws InputError naming `field` or the offending member
/// ("config.environment.strength").
[[nodiscard]] EnvironmentSpec parse_environment_spec(const nlohmann::json& j, const std::string& field);
/// The JSON form parse_environment_spec() reads back to the same spec.
[[nodiscard]] nlohmann::json environment_spec_to_json(const EnvironmentSpec& spec);

/// The light of an Image spec from its decoded map: strength and rotation
/// applied, the sampling distribution built (the costly part, which renders
/// with the same map, strength and rotation can share).
[[nodiscard]] EnvironmentLight image_environment(const EnvironmentSpec& spec, const RgbImage& map);

/// The environment `spec` gives a scene that has (or has not) lights of its
/// own; null for none. `image` is image_environment() of an Image spec
/// (required then: InputError naming config.environment.image otherwise),
/// returned as it is, so renders share it.
/// Appends to `warnings` what the user should know ("auto" lighting a scene).
[[nodiscard]] std::shared_ptr<const EnvironmentLight> make_environment(const EnvironmentSpec& spec,
                                                                       std::shared_ptr<const EnvironmentLight> image,
                                                                       bool scene_has_lights,
                                                                       std::vector<std::string>& warnings);

}  // namespace tessera
