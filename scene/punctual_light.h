#pragma once
/// KHR_lights_punctual: point, spot and directional lights, in world space.
/// They are delta lights: next-event estimation reaches them, BSDF sampling
/// never does (no MIS), and a camera ray never sees them.
///
/// Units as the extension defines them, taken as linear RGB radiometry:
/// point and spot `intensity` is radiant intensity (candela → W/sr), so the
/// irradiance at distance d and incidence θ is I·cos θ / d²; directional
/// `intensity` is irradiance (lux) on a surface facing the light.
#include "core/math.h"

#include <string>

namespace tessera {

struct PunctualLight {
  enum class Type : uint8_t { Point, Spot, Directional };
  Type type = Type::Point;
  vec3 position{0.0f};                ///< world (point, spot)
  vec3 direction{0.0f, 0.0f, -1.0f};  ///< unit, the way the light travels (spot axis, directional): node's −z
  vec3 intensity{1.0f};               ///< colour × intensity
  float range = 0.0f;                 ///< 0 = infinite
  float cos_outer = 0.0f;             ///< spot cone, cos(outerConeAngle)
  float angle_scale = 1.0f;           ///< spot falloff: 1 / max(0.001, cos inner − cos outer)
  float angle_offset = 0.0f;          ///< −cos outer · angle_scale
  std::string name;

  /// Spot cone attenuation exactly as the extension's reference
  /// implementation: smoothstep-like, squared, between the two cones.
  [[nodiscard]] float spot_attenuation(float cos_to_point) const {
    const float a = glm::clamp(cos_to_point * angle_scale + angle_offset, 0.0f, 1.0f);
    return a * a;
  }

  /// The extension's recommended range window (1 at the light, 0 at `range`).
  [[nodiscard]] float range_window(float dist) const {
    if (range <= 0.0f) return 1.0f;
    const float r = dist / range;
    const float r2 = r * r;
    return glm::clamp(1.0f - r2 * r2, 0.0f, 1.0f);
  }

  /// Sets the spot cone from the extension's angles (radians).
  void set_cone(float inner, float outer) {
    cos_outer = std::cos(outer);
    angle_scale = 1.0f / std::max(0.001f, std::cos(inner) - cos_outer);
    angle_offset = -cos_outer * angle_scale;
  }
};

/// What one punctual light delivers to point p: the unit direction to it,
/// the distance (infinite for directional), and Li, such that the reflected
/// radiance is f · Li · |cos θ| with no pdf (a delta).
struct PunctualSample {
  vec3 wi{0.0f};
  float dist = 0.0f;
  vec3 li{0.0f};
};

[[nodiscard]] inline bool sample_punctual(const PunctualLight& l, const vec3& p, PunctualSample& s) {
  if (l.type == PunctualLight::Type::Directional) {
    s.wi = -l.direction;
    s.dist = kInfinity;
    s.li = l.intensity;
    return true;
  }
  const vec3 d = l.position - p;
  const float dist2 = glm::dot(d, d);
  if (!(dist2 > 0.0f) || !std::isfinite(dist2)) return false;
  s.dist = std::sqrt(dist2);
  s.wi = d / s.dist;
  float att = l.range_window(s.dist) / dist2;
  if (l.type == PunctualLight::Type::Spot) att *= l.spot_attenuation(glm::dot(l.direction, -s.wi));
  if (!(att > 0.0f)) return false;
  s.li = l.intensity * att;
  return true;
}

}  // namespace tessera
