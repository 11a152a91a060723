#pragma once
/// Math vocabulary for Tessera: GLM types plus the few floating-point helpers
/// (error bounds, ulp steps) that robust ray tracing needs.
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace tessera {

using glm::dvec3;
using glm::mat3;
using glm::mat4;
using glm::dmat4;
using glm::uvec3;
using glm::vec2;
using glm::vec3;
using glm::vec4;

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kInvPi = 1.0f / kPi;
inline constexpr float kInfinity = std::numeric_limits<float>::infinity();
inline constexpr float kMachineEpsilon = std::numeric_limits<float>::epsilon() * 0.5f;
/// Largest float strictly below 1: samplers clamp to it so values stay in [0,1).
inline constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

/// gamma(n) = n·eps/(1 − n·eps): the bound on relative error after n rounded operations (Higham).
[[nodiscard]] constexpr float gamma(int n) {
  return (n * kMachineEpsilon) / (1 - n * kMachineEpsilon);
}

[[nodiscard]] inline float next_float_up(float v) {
  if (std::isinf(v) && v > 0.f) return v;
  if (v == -0.f) v = 0.f;
  uint32_t ui = std::bit_cast<uint32_t>(v);
  ui = v >= 0 ? ui + 1 : ui - 1;
  return std::bit_cast<float>(ui);
}

[[nodiscard]] inline float next_float_down(float v) {
  if (std::isinf(v) && v < 0.f) return v;
  if (v == 0.f) v = -0.f;
  uint32_t ui = std::bit_cast<uint32_t>(v);
  ui = v > 0 ? ui - 1 : ui + 1;
  return std::bit_cast<float>(ui);
}

[[nodiscard]] inline bool is_finite(const vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

[[nodiscard]] inline float max_component(const vec3& v) { return glm::max(v.x, glm::max(v.y, v.z)); }

/// |v| per component. glm::abs(vec3) goes through a function pointer that
/// g++ leaves as a call in the error-bound code of every hit and ray.
[[nodiscard]] inline vec3 component_abs(const vec3& v) { return vec3(std::abs(v.x), std::abs(v.y), std::abs(v.z)); }

[[nodiscard]] inline int max_dimension(const vec3& v) {
  return (v.x > v.y) ? (v.x > v.z ? 0 : 2) : (v.y > v.z ? 1 : 2);
}

[[nodiscard]] inline float luminance(const vec3& c) {
  return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
}

/// Orthonormal basis around a unit normal (Duff et al. 2017, branchless and
/// continuous except at n.z == 0's sign flip).
inline void make_onb(const vec3& n, vec3& t, vec3& b) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float bb = n.x * n.y * a;
  t = vec3(1.0f + sign * n.x * n.x * a, sign * bb, -sign * n.x);
  b = vec3(bb, sign + n.y * n.y * a, -n.y);
}

}  // namespace tessera
