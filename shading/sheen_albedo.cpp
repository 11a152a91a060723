#include "shading/bsdf_sheen.h"

#include "core/built_once.h"

namespace tessera {

const SheenAlbedo& SheenAlbedo::get() {
  return BuiltOnce<SheenAlbedo>::get([] { return SheenAlbedo(); });
}

bool SheenAlbedo::built() { return BuiltOnce<SheenAlbedo>::built(); }

SheenAlbedo::SheenAlbedo() {
  // Midpoint quadrature in (cos θi, φ): the lobe is smooth but reaches its
  // peak at grazing, so cos θi is sampled finely.
  constexpr int kTheta = 96, kPhi = 48;
  for (int j = 0; j < kRoughness; ++j) {
    const float alpha = sheen::alpha_from_roughness(float(j) / float(kRoughness - 1));
    for (int i = 0; i < kMu; ++i) {
      const float mu = std::max(float(i) / float(kMu - 1), 1e-3f);
      const vec3 wo(std::sqrt(1.0f - mu * mu), 0.0f, mu);
      double sum = 0.0;
      for (int t = 0; t < kTheta; ++t) {
        const float z = (float(t) + 0.5f) / kTheta;
        const float r = std::sqrt(1.0f - z * z);
        for (int p = 0; p < kPhi; ++p) {
          const float phi = 2.0f * kPi * (float(p) + 0.5f) / kPhi;
          const vec3 wi(r * std::cos(phi), r * std::sin(phi), z);
          sum += double(sheen::eval(alpha, wo, wi)) * double(z);
        }
      }
      // dω = dz dφ over the hemisphere: 2π / (kTheta kPhi) per cell.
      e_[j][i] = float(sum * 2.0 * double(kPi) / (kTheta * kPhi));
    }
  }
}

}  // namespace tessera
