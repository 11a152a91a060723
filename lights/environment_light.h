#pragma once
/// The light at infinity that escaped rays see: a uniform radiance or an
/// equirectangular (lat-long) map, importance-sampled by luminance × sin θ.
///
/// Conventions (those of Mitsuba 3's `envmap` with identity to_world), for a
/// direction d leaving the scene, +Y up:
///   u = atan2(d.x, −d.z) / 2π  (mod 1): −Z on the seam u = 0, +X at u = ¼,
///                                       +Z at u = ½, −X at u = ¾;
///   v = θ / π, θ = angle from +Y:       +Y is the top row (row 0).
/// Texel (i, j) of a W × H map sits at its centre u = (i + ½)/W, v = (j + ½)/H;
/// lookups are bilinear, wrapping in u and clamped in v.
/// `rotation_deg` a turns the map about +Y, right-handed: what the map draws
/// in direction ℓ is seen in direction R_y(a)·ℓ, R_y(a) = [[cos a, 0, sin a],
/// [0, 1, 0], [−sin a, 0, cos a]] (a = 90 takes +X to −Z); in u that is
/// u(d) + a/360.
///
/// Plain data, no virtual calls: eval() is on the miss path of every ray.
#include "core/image.h"
#include "core/math.h"
#include "lights/distribution_2d.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace tessera {

/// (u, v) of a direction in the map's own frame (no rotation); d need not be unit.
[[nodiscard]] inline vec2 equirect_uv(const vec3& d) {
  constexpr float inv_2pi = 0.5f * kInvPi;
  float u = std::atan2(d.x, -d.z) * inv_2pi;
  u -= std::floor(u);
  // θ by atan2 rather than acos(d.y): exact near the poles and unit length not needed.
  const float v = std::atan2(std::sqrt(d.x * d.x + d.z * d.z), d.y) * kInvPi;
  return vec2(u, v);
}

/// The unit direction of (u, v) in the map's own frame; inverse of equirect_uv.
[[nodiscard]] inline vec3 equirect_direction(vec2 uv) {
  const float phi = 2.0f * kPi * uv.x, theta = kPi * uv.y;
  const float s = std::sin(theta);
  return vec3(s * std::sin(phi), std::cos(theta), -s * std::cos(phi));
}

struct EnvironmentSample {
  vec3 direction;  ///< unit, from the shading point towards the environment
  vec3 radiance;   ///< eval(direction)
  float pdf;       ///< solid angle; 0 means no sample (skip it)
};

class EnvironmentLight {
 public:
  /// Black: no environment.
  EnvironmentLight() = default;

  /// A constant radiance in every direction. Throws InputError naming `field`
  /// if it is negative or not finite.
  [[nodiscard]] static EnvironmentLight uniform(vec3 radiance, const std::string& field = "environment.radiance");

  /// An equirectangular map (row 0 = +Y) scaled by `strength`, turned by
  /// `rotation_deg` about +Y. The texels must be finite and >= 0 (the loader,
  /// io/environment_image.h, checks files); throws InputError naming
  /// `field` + ".strength" / ".rotation_deg" / ".image" for bad arguments.
  [[nodiscard]] static EnvironmentLight image(const RgbImage& map, float strength, float rotation_deg,
                                              const std::string& field = "environment");

  [[nodiscard]] bool is_uniform() const { return width_ == 0; }
  [[nodiscard]] bool is_black() const { return black_; }
  [[nodiscard]] int width() const { return int(width_); }
  [[nodiscard]] int height() const { return int(height_); }
  [[nodiscard]] float rotation_deg() const { return rotation_deg_; }

  /// Radiance arriving from direction d (d need not be unit).
  [[nodiscard]] vec3 eval(const vec3& d) const {
    if (is_uniform()) return radiance_;
    return lookup(map_uv(d));
  }

  /// Importance sample: the map by its distribution, a uniform environment
  /// uniformly over the sphere.
  [[nodiscard]] EnvironmentSample sample(vec2 u) const;
  /// Solid-angle density of sample() at direction d.
  [[nodiscard]] float pdf(const vec3& d) const;

  /// Cosine-weighted about the unit normal n (any environment): for a uniform
  /// one seen by a diffuse surface this cancels the cosine term exactly.
  [[nodiscard]] EnvironmentSample sample_cosine(vec2 u, const vec3& n) const;
  [[nodiscard]] static float pdf_cosine(const vec3& d, const vec3& n) { return std::max(0.0f, glm::dot(d, n)) * kInvPi; }

  /// Mean radiance over the sphere, (1/4π) ∫ L dω (exact for the bilinear map).
  [[nodiscard]] vec3 average_radiance() const { return average_; }
  /// Luminance power through a disk of the scene's radius, as the other
  /// lights' powers are estimated for light selection: π r² · 4π · mean L.
  [[nodiscard]] double power(float scene_radius) const {
    return 4.0 * double(kPi) * double(kPi) * double(scene_radius) * double(scene_radius) *
           double(luminance(average_));
  }

  /// (u, v) in the map for direction d, rotation included.
  [[nodiscard]] vec2 map_uv(const vec3& d) const {
    vec2 uv = equirect_uv(d);
    uv.x += u_offset_;
    uv.x -= std::floor(uv.x);
    return uv;
  }
  /// The bilinear lookup at (u, v) of the map (strength applied).
  [[nodiscard]] vec3 lookup(vec2 uv) const {
    const float x = uv.x * float(width_) - 0.5f, y = uv.y * float(height_) - 0.5f;
    const float x0f = std::floor(x), y0f = std::floor(y);
    const float fx = x - x0f, fy = y - y0f;
    const int w = int(width_), h = int(height_);
    int i0 = int(x0f) % w;
    if (i0 < 0) i0 += w;
    const int i1 = i0 + 1 == w ? 0 : i0 + 1;
    const int j0 = glm::clamp(int(y0f), 0, h - 1), j1 = glm::clamp(int(y0f) + 1, 0, h - 1);
    const vec3 a = texel(i0, j0), b = texel(i1, j0), c = texel(i0, j1), e = texel(i1, j1);
    return (1.0f - fy) * ((1.0f - fx) * a + fx * b) + fy * ((1.0f - fx) * c + fx * e);
  }
  [[nodiscard]] vec3 texel(int i, int j) const {
    const float* p = &texels_[(size_t(j) * width_ + size_t(i)) * 3];
    return vec3(p[0], p[1], p[2]);
  }
  [[nodiscard]] const Distribution2D& distribution() const { return dist_; }
  /// Memory held: the map and its sampling tables.
  [[nodiscard]] size_t bytes() const { return sizeof(*this) + texels_.size() * sizeof(float) + dist_.bytes(); }

 private:
  vec3 radiance_{0.0f};  ///< the uniform radiance
  std::vector<float> texels_;  ///< RGB, row-major from the top, strength applied
  uint32_t width_ = 0, height_ = 0;
  float rotation_deg_ = 0.0f;
  float u_offset_ = 0.0f;  ///< rotation_deg / 360, in [0, 1)
  float rotation_rad_ = 0.0f;
  Distribution2D dist_;  ///< over the texel cells, in the map's (u, v)
  vec3 average_{0.0f};
  bool black_ = true;
};

}  // namespace tessera
