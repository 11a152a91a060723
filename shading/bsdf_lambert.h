#pragma once
/// Lambertian reflection in the local shading frame (z = normal on wo's side).
#include "shading/bsdf_sample.h"
#include "sampling/warp.h"

namespace tessera::lambert {

[[nodiscard]] inline vec3 eval(const vec3& albedo, const vec3& wo, const vec3& wi) {
  return (wo.z > 0.0f && wi.z > 0.0f) ? albedo * kInvPi : vec3(0.0f);
}

[[nodiscard]] inline float pdf(const vec3& wo, const vec3& wi) {
  return (wo.z > 0.0f && wi.z > 0.0f) ? wi.z * kInvPi : 0.0f;
}

/// Cosine-weighted: f·cos/pdf is the albedo itself.
[[nodiscard]] inline bool sample(const vec3& albedo, vec2 u, BsdfSample& s) {
  s.wi = sample_cosine_hemisphere(u);
  if (!(s.wi.z > 0.0f)) return false;
  s.pdf = s.wi.z * kInvPi;
  s.weight = albedo;
  s.delta = false;
  s.transmit = false;
  return true;
}

}  // namespace tessera::lambert
