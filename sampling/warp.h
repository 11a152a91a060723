#pragma once
/// Warps from [0,1)^2 to directions, and MIS weights.
#include "core/math.h"

namespace tessera {

/// Cosine-weighted hemisphere around +z (Malley's method over a concentric disk).
[[nodiscard]] inline vec3 sample_cosine_hemisphere(vec2 u) {
  const vec2 o = 2.0f * u - vec2(1.0f);
  if (o.x == 0.0f && o.y == 0.0f) return vec3(0.0f, 0.0f, 1.0f);
  float r, theta;
  if (std::abs(o.x) > std::abs(o.y)) {
    r = o.x;
    theta = 0.25f * kPi * (o.y / o.x);
  } else {
    r = o.y;
    theta = 0.5f * kPi - 0.25f * kPi * (o.x / o.y);
  }
  const float x = r * std::cos(theta);
  const float y = r * std::sin(theta);
  const float z = std::sqrt(std::max(0.0f, 1.0f - x * x - y * y));
  return vec3(x, y, z);
}

/// Power heuristic (β = 2) with sample counts folded into the pdfs.
[[nodiscard]] inline float power_heuristic(float nf, float f_pdf, float ng, float g_pdf) {
  const float f = nf * f_pdf;
  const float g = ng * g_pdf;
  if (std::isinf(f * f)) return 1.0f;
  const float d = f * f + g * g;
  return d > 0.0f ? (f * f) / d : 0.0f;
}

}  // namespace tessera
