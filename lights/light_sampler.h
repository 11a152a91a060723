#pragma once
/// Chooses the light for one next-event sample: the emissive triangles as a
/// group (AreaLights then picks one by power) or one punctual light, each in
/// proportion to its estimated power. With no punctual lights the area group
/// has probability exactly 1 and the selection number passes through
/// unchanged, so such scenes sample exactly as without this layer.
///
/// An environment light, when there is one, is chosen first, with
/// probability p_environment() from its power; the rest of the selection
/// number is rescaled onto the other lights.
#include "lights/area_lights.h"
#include "lights/environment_light.h"
#include "scene/punctual_light.h"

#include <vector>

namespace tessera {

struct LightChoice {
  bool area = true;
  uint32_t punctual = 0;  ///< index when !area
  float prob = 1.0f;      ///< probability of this choice
  float u = 0.0f;         ///< the selection number rescaled to [0,1) within the choice
};

class LightSampler {
 public:
  LightSampler() = default;
  /// `area` must outlive the sampler. `scene_radius` sizes a directional
  /// light's power (the irradiance over the scene's cross-section).
  /// `env` (may be null: none) must outlive the sampler too.
  LightSampler(const AreaLights& area, std::vector<PunctualLight> punctual, float scene_radius,
               const EnvironmentLight* env = nullptr);

  [[nodiscard]] bool empty() const { return (!area_ || area_->empty()) && punctual_.empty() && !env_; }
  [[nodiscard]] bool has_environment() const { return env_ != nullptr; }
  [[nodiscard]] const EnvironmentLight& environment() const { return *env_; }
  /// Probability of choosing the environment (0 without one).
  [[nodiscard]] float p_environment() const { return p_env_; }
  [[nodiscard]] bool has_area() const { return area_ && !area_->empty(); }
  [[nodiscard]] bool has_punctual() const { return !punctual_.empty(); }
  [[nodiscard]] const AreaLights& area() const { return *area_; }
  [[nodiscard]] const std::vector<PunctualLight>& punctual() const { return punctual_; }

  [[nodiscard]] LightChoice choose(float u) const {
    LightChoice c;
    if (u < p_area_) {
      c.area = true;
      c.prob = p_area_;
      c.u = std::min(u / p_area_, kOneMinusEpsilon);
      return c;
    }
    c.area = false;
    const float up = (u - p_area_) / (1.0f - p_area_);
    // First i with cdf_[i+1] > up (zero-power lights have empty intervals).
    size_t lo = 0, hi = punctual_.size();
    while (lo + 1 < hi) {
      const size_t mid = (lo + hi) / 2;
      if (cdf_[mid] <= up) lo = mid;
      else hi = mid;
    }
    c.punctual = uint32_t(lo);
    c.prob = (1.0f - p_area_) * (cdf_[lo + 1] - cdf_[lo]);
    return c;
  }

  /// Probability of having chosen the area group (for MIS at an emitter hit:
  /// times AreaLights::pdf_area).
  [[nodiscard]] float pdf_area(uint32_t instance, uint32_t prim) const {
    return area_weight_ * area_->pdf_area(instance, prim);
  }

 private:
  /// Sets the area/punctual split and the punctual cdf; returns their total power.
  double choose_among_others(const AreaLights& area, float scene_radius);

  const AreaLights* area_ = nullptr;
  std::vector<PunctualLight> punctual_;
  std::vector<float> cdf_;  ///< over punctual lights, size n+1
  float p_area_ = 1.0f;
  const EnvironmentLight* env_ = nullptr;
  float p_env_ = 0.0f;
  float area_weight_ = 1.0f;  ///< p_area_ · (1 − p_env_)
};

/// Estimated emitted power of a punctual light (luminance), for light selection.
[[nodiscard]] double punctual_power(const PunctualLight& l, float scene_radius);

}  // namespace tessera
