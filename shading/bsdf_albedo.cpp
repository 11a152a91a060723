#include "shading/bsdf_albedo.h"

#include "shading/bsdf_ggx.h"

#include "core/built_once.h"

namespace tessera {

const SpecularAlbedo& SpecularAlbedo::get() {
  return BuiltOnce<SpecularAlbedo>::get([] { return SpecularAlbedo(); });
}

bool SpecularAlbedo::built() { return BuiltOnce<SpecularAlbedo>::built(); }

SpecularAlbedo::SpecularAlbedo() {
  // Stratified visible-normal quadrature: f·cos/pdf of the lobe is
  // F(wo·h)·G2/G1, and Schlick's F = F0(1 − S) + S splits it into A and B.
  constexpr int kStrata = 48;
  for (int j = 0; j < kAlpha; ++j) {
    const float r = float(j) / float(kAlpha - 1);
    const float alpha = r * r;
    const ggx::Distribution d{alpha};
    for (int i = 0; i < kMu; ++i) {
      const float x = float(i) / float(kMu - 1);
      const float mu = glm::clamp(x * x, 1e-4f, 1.0f);
      if (alpha < ggx::kSmoothAlpha) {  // a mirror reflects F(μ)
        const float s = ggx::schlick_weight(mu);
        a_[j][i] = 1.0f - s;
        b_[j][i] = s;
        continue;
      }
      const vec3 wo(std::sqrt(1.0f - mu * mu), 0.0f, mu);
      double a = 0.0, b = 0.0;
      for (int sy = 0; sy < kStrata; ++sy) {
        for (int sx = 0; sx < kStrata; ++sx) {
          const vec2 u((float(sx) + 0.5f) / kStrata, (float(sy) + 0.5f) / kStrata);
          const vec3 h = d.sample_visible(wo, u);
          const vec3 wi = ggx::reflect(wo, h);
          if (!(wi.z > 0.0f)) continue;
          const double w = double(d.G2(wo, wi)) / double(d.G1(wo));
          const double s = ggx::schlick_weight(glm::dot(wo, h));
          a += (1.0 - s) * w;
          b += s * w;
        }
      }
      a_[j][i] = float(a / (kStrata * kStrata));
      b_[j][i] = float(b / (kStrata * kStrata));
    }
    // Cosine-weighted average over μ: ∫ E(μ) 2μ dμ = ∫ E(x²) 4x³ dx with
    // μ = x², by the trapezoid rule on the table's own x grid.
    double aa = 0.0, bb = 0.0;
    for (int i = 0; i + 1 < kMu; ++i) {
      const double x0 = double(i) / (kMu - 1), x1 = double(i + 1) / (kMu - 1);
      const double w0 = 4 * x0 * x0 * x0, w1 = 4 * x1 * x1 * x1;
      aa += 0.5 * (x1 - x0) * (w0 * a_[j][i] + w1 * a_[j][i + 1]);
      bb += 0.5 * (x1 - x0) * (w0 * b_[j][i] + w1 * b_[j][i + 1]);
    }
    a_avg_[j] = float(aa);
    b_avg_[j] = float(bb);
  }
}

}  // namespace tessera
