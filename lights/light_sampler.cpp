#include "lights/light_sampler.h"

namespace tessera {

double punctual_power(const PunctualLight& l, float scene_radius) {
  const double i = luminance(l.intensity);
  switch (l.type) {
    case PunctualLight::Type::Point: return 4.0 * kPi * i;
    case PunctualLight::Type::Spot: {
      // Solid angle of the cone halfway through the falloff.
      const double cos_mid = l.cos_outer + 0.5 / double(l.angle_scale);
      return 2.0 * kPi * std::max(1e-4, 1.0 - std::min(1.0, cos_mid)) * i;
    }
    case PunctualLight::Type::Directional: return kPi * double(scene_radius) * double(scene_radius) * i;
  }
  return 0.0;
}

LightSampler::LightSampler(const AreaLights& area, std::vector<PunctualLight> punctual, float scene_radius,
                           const EnvironmentLight* env)
    : area_(&area), punctual_(std::move(punctual)), env_(env) {
  const double other_power = choose_among_others(area, scene_radius);
  area_weight_ = p_area_;
  if (!env_) return;
  const bool others = !area.empty() || !punctual_.empty();
  if (!others) {
    p_env_ = 1.0f;
  } else {
    const double env_power = std::max(0.0, env_->power(scene_radius));
    p_env_ = env_power + other_power > 0.0 ? float(env_power / (env_power + other_power)) : 0.5f;
    // Keep every light reachable whatever the power estimates say.
    p_env_ = glm::clamp(p_env_, 0.05f, 0.95f);
  }
  area_weight_ = p_area_ * (1.0f - p_env_);
}

double LightSampler::choose_among_others(const AreaLights& area, float scene_radius) {
  const double area_power = area.empty() ? 0.0 : area.total_power();
  if (punctual_.empty()) {
    p_area_ = 1.0f;
    return area_power;
  }
  std::vector<double> power(punctual_.size());
  double sum = 0.0;
  for (size_t i = 0; i < punctual_.size(); ++i) sum += power[i] = std::max(0.0, punctual_power(punctual_[i], scene_radius));
  if (!(sum > 0.0)) {  // all black: sample them uniformly (they contribute nothing either way)
    for (double& p : power) p = 1.0;
    sum = double(power.size());
  }
  cdf_.resize(punctual_.size() + 1);
  double acc = 0.0;
  cdf_[0] = 0.0f;
  for (size_t i = 0; i < punctual_.size(); ++i) {
    acc += power[i];
    cdf_[i + 1] = float(acc / sum);
  }
  cdf_.back() = 1.0f;
  p_area_ = area.empty() ? 0.0f : float(area_power / (area_power + sum));
  // Keep both groups reachable whatever the power estimates say.
  if (!area.empty()) p_area_ = glm::clamp(p_area_, 0.05f, 0.95f);
  return area_power + sum;
}

}  // namespace tessera
