#pragma once
/// Directional albedo of the single-scattering GGX lobe with Schlick
/// Fresnel, tabulated once: E(μ, α, F0, F90) = F0·A(μ, α) + F90·B(μ, α)
/// (Schlick, F0 + (F90 − F0)(1 − cos)⁵, is linear in both; F90 is 1 but
/// under KHR_materials_specular), and its cosine-weighted hemispherical average
/// E_avg(α, F0) = F0·Ā(α) + B̄(α). The principled BRDF weights its diffuse
/// lobe by (1 − E(μo))(1 − E(μi)) / (1 − E_avg) (Kelemen & Szirmay-Kalos
/// 2001; Kulla & Conty 2017), which is reciprocal and makes the pair
/// conserve energy exactly: a white dielectric reflects E(μo) + (1 − E(μo)).
#include "core/math.h"

namespace tessera {

class SpecularAlbedo {
 public:
  // Both axes are sampled in their square roots (√μ, √α = roughness), where
  // the albedo changes fastest: near grazing and near smooth.
  static constexpr int kMu = 32;     ///< √cos θ samples, 0..1
  static constexpr int kAlpha = 32;  ///< √α samples, 0..1

  /// The process-wide table (built on first use, tens to hundreds of ms,
  /// thread-safe). A render builds it before its timed loop
  /// (scheduler/render_session.cpp), so no sample pays for it.
  [[nodiscard]] static const SpecularAlbedo& get();
  /// Whether the table has been built in this process.
  [[nodiscard]] static bool built();

  /// E(μ) for F0 and F90 (bilinear in μ and α).
  [[nodiscard]] float E(float mu, float alpha, float f0, float f90 = 1.0f) const {
    const vec2 ab = lookup(a_, b_, mu, alpha);
    return f0 * ab.x + f90 * ab.y;
  }
  [[nodiscard]] float E_avg(float alpha, float f0, float f90 = 1.0f) const {
    const float x = std::sqrt(glm::clamp(alpha, 0.0f, 1.0f)) * float(kAlpha - 1);
    const int i = std::min(int(x), kAlpha - 2);
    const float t = x - float(i);
    const float a = (1 - t) * a_avg_[i] + t * a_avg_[i + 1];
    const float b = (1 - t) * b_avg_[i] + t * b_avg_[i + 1];
    return f0 * a + f90 * b;
  }

 private:
  SpecularAlbedo();
  static vec2 lookup(const float (&a)[kAlpha][kMu], const float (&b)[kAlpha][kMu], float mu, float alpha) {
    const float x = std::sqrt(glm::clamp(mu, 0.0f, 1.0f)) * float(kMu - 1);
    const float y = std::sqrt(glm::clamp(alpha, 0.0f, 1.0f)) * float(kAlpha - 1);
    const int i = std::min(int(x), kMu - 2), j = std::min(int(y), kAlpha - 2);
    const float tx = x - float(i), ty = y - float(j);
    auto bl = [&](const float (&t)[kAlpha][kMu]) {
      return (1 - ty) * ((1 - tx) * t[j][i] + tx * t[j][i + 1]) + ty * ((1 - tx) * t[j + 1][i] + tx * t[j + 1][i + 1]);
    };
    return vec2(bl(a), bl(b));
  }

  float a_[kAlpha][kMu], b_[kAlpha][kMu];
  float a_avg_[kAlpha], b_avg_[kAlpha];
};

}  // namespace tessera
