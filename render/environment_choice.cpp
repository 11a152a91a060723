#include "render/environment_choice.h"

#include "render/json_fields.h"

#include <cmath>

namespace tessera {
namespace {

using nlohmann::json;
using namespace json_fields;

const char* const kForms =
    "\"auto\", \"none\", [r, g, b], {\"radiance\": [r, g, b], \"visible\": true} or "
    "{\"image\": FILE, \"strength\": 1, \"rotation_deg\": 0, \"visible\": true}";

/// Radiance is float in the renderer; far past any real sky (the sun is ~1e9
/// in W/m²/sr) a value is taken for a mistake.
constexpr double kMaxRadiance = 1e10;

vec3 radiance(const json& v, const std::string& field) {
  const dvec3 r = vector3(v, field);
  for (int c = 0; c < 3; ++c)
    if (r[c] < 0.0 || r[c] > kMaxRadiance)
      bad(field + "[" + std::to_string(c) + "]", "expected radiance in [0, 1e10]" + got(v[size_t(c)]));
  return vec3(r);
}

}  // namespace

EnvironmentSpec parse_environment_spec(const json& j, const std::string& field) {
  EnvironmentSpec s;
  if (j.is_string()) {
    const std::string name = j.get<std::string>();
    if (name == "auto") return s;
    if (name == "none") {
      s.kind = EnvironmentSpec::Kind::None;
      return s;
    }
    bad(field, std::string("expected ") + kForms + got(j));
  }
  if (j.is_array()) {
    s.kind = EnvironmentSpec::Kind::Uniform;
    s.radiance = radiance(j, field);
    return s;
  }
  if (!j.is_object()) bad(field, std::string("expected ") + kForms + got(j));
  if (j.contains("image")) {
    only_keys(j, field, {"image", "strength", "rotation_deg", "visible"});
    const json& f = j["image"];
    if (!f.is_string() || f.get<std::string>().empty())
      bad(field + ".image", "expected a file name (or a data: URI on the server)" + got(f));
    s.kind = EnvironmentSpec::Kind::Image;
    s.image = f.get<std::string>();
    if (j.contains("strength")) {
      const double st = number(j["strength"], field + ".strength");
      if (st < 0.0 || st > kMaxRadiance) bad(field + ".strength", "expected a number in [0, 1e10]" + got(j["strength"]));
      s.strength = float(st);
    }
    if (j.contains("rotation_deg")) s.rotation_deg = float(number(j["rotation_deg"], field + ".rotation_deg"));
  } else if (j.contains("radiance")) {
    only_keys(j, field, {"radiance", "visible"});
    s.kind = EnvironmentSpec::Kind::Uniform;
    s.radiance = radiance(j["radiance"], field + ".radiance");
  } else {
    bad(field, std::string("an environment object gives \"image\" or \"radiance\": expected ") + kForms + got(j));
  }
  if (j.contains("visible")) s.visible = boolean(j["visible"], field + ".visible");
  return s;
}

json environment_spec_to_json(const EnvironmentSpec& s) {
  switch (s.kind) {
    case EnvironmentSpec::Kind::Auto: return "auto";
    case EnvironmentSpec::Kind::None: return "none";
    case EnvironmentSpec::Kind::Uniform:
      if (s.visible) return json{s.radiance.x, s.radiance.y, s.radiance.z};
      return json{{"radiance", {s.radiance.x, s.radiance.y, s.radiance.z}}, {"visible", false}};
    case EnvironmentSpec::Kind::Image:
      return json{{"image", s.image}, {"strength", s.strength}, {"rotation_deg", s.rotation_deg}, {"visible", s.visible}};
  }
  return "auto";
}

EnvironmentLight image_environment(const EnvironmentSpec& spec, const RgbImage& map) {
  return EnvironmentLight::image(map, spec.strength, spec.rotation_deg, "config.environment");
}

std::shared_ptr<const EnvironmentLight> make_environment(const EnvironmentSpec& spec,
                                                         std::shared_ptr<const EnvironmentLight> image,
                                                         bool scene_has_lights, std::vector<std::string>& warnings) {
  switch (spec.kind) {
    case EnvironmentSpec::Kind::None: return nullptr;
    case EnvironmentSpec::Kind::Auto:
      if (scene_has_lights) return nullptr;
      warnings.push_back(
          "the scene has no light (no emissive material, no KHR_lights_punctual): a uniform white environment of "
          "radiance 1 lights it; the config key environment chooses another (\"none\", [r, g, b] or "
          "{\"image\": \"sky.exr\"})");
      return std::make_shared<const EnvironmentLight>(
          EnvironmentLight::uniform(vec3(kAutoEnvironmentRadiance), "config.environment"));
    case EnvironmentSpec::Kind::Uniform:
      return std::make_shared<const EnvironmentLight>(EnvironmentLight::uniform(spec.radiance, "config.environment"));
    case EnvironmentSpec::Kind::Image:
      if (!image)  // the front end reads the map; the lab's studies read none
        throw InputError(InputError::Kind::Invalid, "config.environment.image",
                         "this command reads no environment map ('" + spec.image +
                             "'); tessera render and tessera serve do, or give a uniform environment [r, g, b]");
      return image;
  }
  return nullptr;
}

}  // namespace tessera
