#pragma once
/// Surface materials. The foundation renders glTF metallic-roughness with
/// metallic 0 as Lambertian diffuse; emission is one-sided.
#include "math.h"

#include <string>

namespace tessera {

struct Material {
  std::string name;
  vec3 base_color{0.8f};  ///< linear RGB reflectance
  vec3 emission{0.0f};    ///< emissiveFactor × KHR_materials_emissive_strength
  [[nodiscard]] bool emissive() const { return emission.x > 0.0f || emission.y > 0.0f || emission.z > 0.0f; }
};

}  // namespace tessera
