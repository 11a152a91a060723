#pragma once
/// One next-event sample of a light, as the point it lights sees it: the
/// same plain type for every kind of light (emissive triangles, point, spot
/// and directional lights, the environment), so direct lighting reads one
/// way whatever it sampled.
#include "lights/light_sampler.h"

#include <cmath>

namespace tessera {

struct LightSample {
  vec3 wi{0.0f};          ///< unit direction from the lit point towards the light
  float dist = 0.0f;      ///< distance to the light along wi; kInfinity for a light at infinity
  vec3 li{0.0f};          ///< radiance arriving along −wi if nothing blocks it
  /// Solid-angle density of wi, the light's selection probability included.
  /// A delta light has no density: this is its selection probability alone,
  /// and the reflected radiance is f · li · |cos θ| / pdf.
  float pdf = 0.0f;
  bool is_delta = false;  ///< a point or a direction: BSDF sampling never finds it, so no MIS
  /// Where a shadow ray ends (not used at infinity): the sampled point, with
  /// the error bound and normal of the surface it lies on. A delta light's
  /// point lies on no surface (p_error and n are zero).
  vec3 p{0.0f};
  vec3 p_error{0.0f};
  vec3 n{0.0f};

  [[nodiscard]] bool infinite() const { return std::isinf(dist); }
};

/// The emitter hook of sample_light() that looks nothing up: every point
/// sampled on an emissive triangle emits its material's constant radiance.
/// A caller that knows materials (emissive textures, alpha masks) passes its
/// own: called as emitter(point, li) for an area-light sample only, it
/// returns false to drop the sample and may replace li.
struct ConstantEmitters {
  constexpr bool operator()(const AreaSample&, vec3&) const { return true; }
};

/// A point on the emissive triangles, seen from `p`. `prob` is the
/// probability the area group was chosen with, `u_select` picks the
/// triangle, `u` the point on it. False when the point coincides with p or
/// faces away from it.
template <typename Emitter>
[[nodiscard, gnu::always_inline]] inline bool sample_area_light(const AreaLights& area, float prob, float u_select,
                                                                vec2 u, const vec3& p, const Emitter& emitter,
                                                                LightSample& s) {
  const AreaSample a = area.sample(u_select, glm::min(u, vec2(kOneMinusEpsilon)));
  const vec3 to_light = a.p - p;
  const float dist2 = glm::dot(to_light, to_light);
  if (!(dist2 > 0.0f)) return false;
  s.dist = std::sqrt(dist2);
  s.wi = to_light / s.dist;
  float cos_l = -glm::dot(a.normal, s.wi);
  if (a.two_sided) cos_l = std::abs(cos_l);
  if (cos_l <= 0.0f) return false;
  s.li = a.radiance;
  if (!emitter(a, s.li)) return false;
  s.pdf = prob * a.pdf_area * dist2 / cos_l;  // area measure to solid angle
  s.is_delta = false;
  s.p = a.p;
  s.p_error = a.p_error;
  s.n = a.normal;
  return true;
}

/// A punctual light seen from `p`, chosen with probability `prob`. False
/// where it delivers nothing (outside its range or cone, or at p itself).
[[nodiscard, gnu::always_inline]] inline bool sample_punctual_light(const PunctualLight& l, float prob, const vec3& p,
                                                                    LightSample& s) {
  PunctualSample ps;
  if (!sample_punctual(l, p, ps)) return false;
  s.wi = ps.wi;
  s.dist = ps.dist;
  s.li = ps.li;
  s.pdf = prob;
  s.is_delta = true;
  s.p = l.position;
  s.p_error = vec3(0.0f);
  s.n = vec3(0.0f);
  return true;
}

/// Chooses a light with `u_choose` and samples it for the point `p` (`u`:
/// the point on an emissive triangle). kArea and kDelta say whether the
/// caller's scenes have area and punctual lights; without punctual lights
/// the area group is chosen with probability 1 and u_choose picks the
/// triangle unchanged, with no light-type branch. False when the sample
/// carries no light (see sample_area_light and sample_punctual_light).
template <bool kArea, bool kDelta, typename Emitter = ConstantEmitters>
[[nodiscard, gnu::always_inline]] inline bool sample_light(const LightSampler& lights, float u_choose, vec2 u,
                                                           const vec3& p, LightSample& s, const Emitter& emitter = {}) {
  LightChoice ch;
  if constexpr (kDelta) ch = lights.choose(u_choose);
  else ch.u = u_choose;
  if (ch.area) {
    if constexpr (kArea) return sample_area_light(lights.area(), ch.prob, ch.u, u, p, emitter, s);
    else return false;
  }
  if constexpr (kDelta) return sample_punctual_light(lights.punctual()[ch.punctual], ch.prob, p, s);
  else return false;
}

/// The density with which next-event estimation at a point of shading
/// normal n samples direction d of the environment (d unit), its selection
/// probability not included: a map by its importance distribution; a uniform
/// environment cosine-weighted about n, which cancels the cosine of a diffuse
/// surface exactly: zero variance where uniform sphere sampling has 5/3 (ρL)²
/// (tests/lights/environment_nee_test.cpp measures both).
[[nodiscard, gnu::always_inline]] inline float environment_nee_pdf(const EnvironmentLight& env, const vec3& d,
                                                                   const vec3& n) {
  return env.is_uniform() ? EnvironmentLight::pdf_cosine(d, n) : env.pdf(d);
}

/// A direction towards the environment for the point `p` of shading normal
/// n, chosen with probability `prob` (see environment_nee_pdf).
[[nodiscard, gnu::always_inline]] inline bool sample_environment_light(const EnvironmentLight& env, float prob, vec2 u,
                                                                       const vec3& n, LightSample& s) {
  const EnvironmentSample e = env.is_uniform() ? env.sample_cosine(u, n) : env.sample(u);
  if (!(e.pdf > 0.0f)) return false;
  s.wi = e.direction;
  s.dist = kInfinity;
  s.li = e.radiance;
  s.pdf = prob * e.pdf;
  s.is_delta = false;
  return true;
}

/// sample_light() with an environment beside the other lights (kEnv: the
/// caller's scenes may have one): the environment is chosen with probability
/// lights.p_environment(), the other lights share the rest. Without kEnv it
/// is sample_light() itself.
template <bool kArea, bool kDelta, bool kEnv, typename Emitter = ConstantEmitters>
[[nodiscard, gnu::always_inline]] inline bool sample_any_light(const LightSampler& lights, float u_choose, vec2 u,
                                                               const vec3& p, const vec3& n, LightSample& s,
                                                               const Emitter& emitter = {}) {
  if constexpr (kEnv) {
    const float p_env = lights.p_environment();
    if (u_choose < p_env) return sample_environment_light(lights.environment(), p_env, u, n, s);
    const float rest = 1.0f - p_env;
    if (!sample_light<kArea, kDelta>(lights, std::min((u_choose - p_env) / rest, kOneMinusEpsilon), u, p, s, emitter))
      return false;
    s.pdf *= rest;
    return true;
  } else {
    return sample_light<kArea, kDelta>(lights, u_choose, u, p, s, emitter);
  }
}

}  // namespace tessera
