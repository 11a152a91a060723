#pragma once
/// The path loop (PathIntegrator::radiance_path), its steps and
/// render_tile_with, included by path_integrator_variant.cpp, which compiles
/// them for one variant per translation unit, and by
/// path_integrator_record.cpp. The steps are plain functions on plain data,
/// forced inline: each variant's loop compiles as one function with its
/// state in registers, and a step the variant leaves out compiles away.
#include "lights/light_sample.h"
#include "render/path_integrator.h"
#include "sampling/sampler.h"
#include "sampling/warp.h"
#include "shading/material_eval.h"
#include "shading/shading_point.h"
#include "shading/surface_interaction.h"

namespace tessera {

/// Whether variant F shades each hit from its own data (interpolated
/// normals, vertex colours, textures, specular lobes). Otherwise a hit
/// shades with its geometric normal turned to the viewer, reads no vertex
/// attribute and no texture, and its BSDF is Lambertian.
template <FeatureSet F>
inline constexpr bool kShadesPerHit = (F & (feat::kShadingNormals | feat::kVertexColors | feat::kTextures |
                                            feat::kNormalMaps | feat::kSpecular | feat::kTransmission)) != 0;

/// A surface vertex of a path: where it lies, its shading frame and
/// material, and the direction back along the path.
struct PathVertex {
  SurfaceInteraction si;
  ShadingPoint sp;
  const Material* mat = nullptr;
  vec3 wo{0.0f};      ///< unit, towards the previous vertex
  float cos_o = 0.0f;  ///< of wo and the front-face normal: negative on the back face
  vec3 wo_l{0.0f};    ///< wo in the shading frame (variants that shade per hit)

  /// Emitters are one-sided unless their material is doubleSided.
  [[nodiscard]] bool emits_towards_wo() const {
    return mat->emissive() && (cos_o > 0.0f || (mat->double_sided && cos_o < 0.0f));
  }
};

/// The direction a vertex continues the path in, sampled from its BSDF.
struct PathBounce {
  vec3 wi{0.0f};       ///< unit, world space
  vec3 weight{1.0f};   ///< f·|cos θ| / pdf: what the throughput is multiplied by
  float pdf = 0.0f;    ///< solid-angle pdf; a delta lobe: its selection probability
  bool delta = false;  ///< from a delta lobe, which light sampling cannot reach: no MIS
  bool nee = false;    ///< the vertex also sampled the lights, so an emitter found along wi is weighted by MIS
  vec3 n{0.0f};        ///< the vertex's shading normal: where NEE aimed at a uniform environment
};

/// What a camera ray found first: its alpha, and the AOV values (render/aov.h)
/// when the config asks for them.
struct FirstHit {
  bool hit = false;  ///< a surface
  bool opaque = false;  ///< alpha 1: a surface, or a visible environment
  vec3 albedo{0.0f};
  vec3 normal{0.0f};
  vec3 position{0.0f};
  float depth = 0.0f;
};

/// The AOV albedo of a BSDF: the diffuse colour plus the specular F0 (a
/// metal's colour), 1 for a dielectric's transmission (what denoisers expect
/// of glass).
[[nodiscard]] inline vec3 aov_albedo(const Bsdf& b) {
  if (b.kind == Bsdf::Kind::Lambert) return b.albedo;
  const vec3 reflect = glm::min(b.pr.diffuse + b.pr.f0, vec3(1.0f));
  return (1.0f - b.mix_t) * reflect + vec3(b.mix_t);
}

/// A BSDF's response to light arriving along one direction.
struct BsdfValue {
  vec3 f{0.0f};
  float cos = 0.0f;  ///< |cos θ| at the shading normal
  float pdf = 0.0f;  ///< the BSDF's own pdf of that direction, for MIS
};

/// The hit the path ray finds, alpha-tested where variant F has masks.
template <FeatureSet F>
bool PathIntegrator::intersect(Ray& ray, SurfaceHit& hit, TraceCounters& c) const {
  if constexpr ((F & feat::kAlphaMask) != 0) return accel_.intersect(ray, hit, c, alpha_);
  else return accel_.intersect(ray, hit, c);
}

template <FeatureSet F>
bool PathIntegrator::occluded(const Ray& ray, TraceCounters& c) const {
  if constexpr ((F & feat::kAlphaMask) != 0) return accel_.occluded(ray, c, alpha_);
  else return accel_.occluded(ray, c);
}

template <FeatureSet F>
PathVertex PathIntegrator::make_vertex(const Ray& ray, const SurfaceHit& hit) const {
  const Instance& inst = scene_.instances[hit.instance];
  const Mesh& mesh = scene_.meshes[inst.mesh];
  PathVertex v;
  v.si = make_interaction(mesh, inst, hit);
  v.mat = &scene_.materials[v.si.material];
  v.wo = -ray.direction();
  v.cos_o = glm::dot(v.si.ng, v.wo);
  if constexpr (kShadesPerHit<F>) {
    v.sp = make_shading_point<F>(scene_, mesh, inst, hit, v.si, v.wo, *v.mat);
    v.wo_l = v.sp.to_local(v.wo);
  } else {
    v.sp.front = v.cos_o >= 0.0f;
    v.sp.ng = v.sp.n = v.sp.front ? v.si.ng : -v.si.ng;  // two-sided Lambertian: the normal facing the viewer
  }
  return v;
}

/// MIS weight of the emission at v, which the BSDF sample `prev` found:
/// the previous vertex's light samples could have found the same point, so
/// the power heuristic weighs the two (counting that vertex's light
/// samples). 1 when no light sample could have: a camera ray, a delta
/// lobe, or a vertex that sampled no light.
template <FeatureSet F>
float PathIntegrator::emission_mis_weight(const PathVertex& v, const Ray& ray, const SurfaceHit& hit,
                                          const PathBounce& prev) const {
  if constexpr ((F & feat::kAreaLights) != 0) {
    if (prev.nee && !prev.delta) {
      const float dist2 = hit.t * hit.t * glm::dot(ray.direction(), ray.direction());
      const float light_pdf = lights_.pdf_area(hit.instance, hit.prim) * dist2 / std::abs(v.cos_o);
      return power_heuristic(1.0f, prev.pdf, float(cfg_.light_samples_per_point()), light_pdf);
    }
  }
  return 1.0f;
}

/// sample_light's emitter hook for variant F: an emitter's alpha mask
/// drops the points it cuts away (they neither shade nor light), and an
/// emissive texture gives the radiance at the point.
template <FeatureSet F>
struct EmitterMaterial {
  const Scene& scene;
  const AlphaTest& alpha;

  [[gnu::always_inline]] bool operator()(const AreaSample& a, vec3& li) const {
    if constexpr ((F & (feat::kTextures | feat::kAlphaMask)) != 0) {
      const Instance& inst = scene.instances[a.instance];
      const Mesh& mesh = scene.meshes[inst.mesh];
      if constexpr ((F & feat::kAlphaMask) != 0) {
        if (mesh.alpha_masked && !alpha.accept(inst.mesh, a.prim, a.b1, a.b2)) return false;
      }
      if constexpr ((F & feat::kTextures) != 0) {
        const Material& mat = scene.materials[mesh.triangle_material[a.prim]];
        if (mat.emissive_tex.used()) {
          const uvec3 vi = mesh.triangles[a.prim];
          const std::vector<vec2>& uv = mesh.uv[mat.emissive_tex.texcoord];
          ShadingPoint sp;
          if (!uv.empty())
            sp.uv[mat.emissive_tex.texcoord] = (1.0f - a.b1 - a.b2) * uv[vi.x] + a.b1 * uv[vi.y] + a.b2 * uv[vi.z];
          li = eval_emission<F>(scene, mat, sp);
        }
      }
    }
    return true;
  }
};

/// The BSDF at v for light arriving along wi, the direction of a light
/// sample (`delta`: a delta light, whose contribution MIS leaves alone, so
/// the pdf is not needed). False when no light from wi is reflected: wi lies
/// below the surface, the shading and geometric normals disagree on its
/// side, or f is black.
template <FeatureSet F>
[[nodiscard, gnu::always_inline]] inline bool eval_bsdf(const Bsdf& bsdf, const PathVertex& v, const vec3& wi,
                                                        bool delta, BsdfValue& e) {
  if constexpr (!kShadesPerHit<F>) {
    e.cos = glm::dot(v.sp.n, wi);
    if (e.cos <= 0.0f) return false;
    e.f = bsdf.albedo * kInvPi;
    e.pdf = e.cos * kInvPi;
  } else {
    const vec3 wl = v.sp.to_local(wi);
    if (wl.z * glm::dot(v.sp.ng, wi) <= 0.0f) return false;
    e.f = bsdf.eval(v.wo_l, wl);
    if (!(max_component(e.f) > 0.0f)) return false;
    e.cos = std::abs(wl.z);
    e.pdf = delta ? 0.0f : bsdf.pdf(v.wo_l, wl);
  }
  return true;
}

/// The shadow ray from v to the light sample. Both ends leave their
/// surfaces by their error bounds, so the ray stops short of the light
/// without a fixed epsilon; a delta light's point lies on no surface, and a
/// ray to a light at infinity has no end.
[[nodiscard, gnu::always_inline]] inline Ray shadow_ray(const PathVertex& v, const LightSample& ls) {
  const vec3 o = offset_ray_origin(v.si.p, v.si.p_error, v.sp.ng, ls.wi);
  if (ls.infinite()) return Ray(o, ls.wi);
  const vec3 end = ls.is_delta ? ls.p : offset_ray_origin(ls.p, ls.p_error, ls.n, -ls.wi);
  return Ray(o, end - o, 1.0f);
}

/// Next-event estimation at v: light_samples[0] × light_samples[1] light
/// samples, stratified over the point on an area light, each weighted
/// against BSDF sampling by the power heuristic (a delta light, which BSDF
/// sampling never finds, by 1). Returns their sum; the caller averages.
template <FeatureSet F, typename Sampler, typename Recorder>
vec3 PathIntegrator::direct_lighting(Sampler& sampler, const PathVertex& v, const Bsdf& bsdf, TraceCounters& c,
                                     Recorder& rec) const {
  constexpr bool kArea = (F & feat::kAreaLights) != 0;
  constexpr bool kDelta = (F & feat::kDeltaLights) != 0;
  constexpr bool kEnv = (F & feat::kEnvironment) != 0;
  const int nx = cfg_.light_samples[0];
  const int ny = cfg_.light_samples[1];
  const float n_light = float(cfg_.light_samples_per_point());
  const EmitterMaterial<F> emitter{scene_, alpha_};
  vec3 Ld(0.0f);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const vec2 u2 = sampler.get2d();
      const float u_choose = sampler.get1d();
      const vec2 u((float(i) + u2.x) / float(nx), (float(j) + u2.y) / float(ny));
      LightSample ls;
      if (!sample_any_light<kArea, kDelta, kEnv>(lights_, u_choose, u, v.si.p, v.sp.n, ls, emitter)) continue;
      if (!(ls.pdf > 0.0f)) continue;
      BsdfValue fb;
      if (!eval_bsdf<F>(bsdf, v, ls.wi, ls.is_delta, fb)) continue;
      const Ray shadow = shadow_ray(v, ls);
      ++c.shadow_rays;
      rec.on_shadow(shadow);
      if (occluded<F>(shadow, c)) continue;
      const float w = ls.is_delta ? 1.0f : power_heuristic(n_light, ls.pdf, 1.0f, fb.pdf);
      Ld += fb.f * ls.li * (fb.cos * w / ls.pdf);
    }
  }
  return Ld;
}

/// The direction the path continues in from v, sampled from its BSDF.
/// False ends the path: the BSDF gave no direction, or one on the wrong
/// geometric side (reflection must stay on wo's side, transmission cross it).
template <FeatureSet F, typename Sampler>
[[nodiscard, gnu::always_inline]] inline bool sample_bsdf(Sampler& sampler, const PathVertex& v, const Bsdf& bsdf,
                                                          PathBounce& b) {
  if constexpr (!kShadesPerHit<F>) {
    // Cosine-weighted, so f·cos/pdf is the albedo.
    const vec2 u = sampler.get2d();
    vec3 t, bt;
    make_onb(v.sp.n, t, bt);
    const vec3 local = sample_cosine_hemisphere(u);
    b.wi = glm::normalize(local.x * t + local.y * bt + local.z * v.sp.n);
    const float cos_i = glm::dot(b.wi, v.sp.n);
    if (!(cos_i > 0.0f)) return false;
    b.weight = bsdf.albedo;
    b.pdf = cos_i * kInvPi;
    b.delta = false;
  } else {
    const float u_lobe = bsdf.needs_lobe_choice() ? sampler.get1d() : 0.0f;
    const vec2 u = sampler.get2d();
    BsdfSample bs;
    if (!bsdf.sample(v.wo_l, u_lobe, u, bs)) return false;
    b.wi = glm::normalize(v.sp.to_world(bs.wi));
    const float side = glm::dot(v.sp.ng, b.wi);
    if (bs.transmit ? !(side < 0.0f) : !(side > 0.0f)) return false;
    b.weight = bs.weight;
    b.pdf = bs.pdf;
    b.delta = bs.delta;
  }
  return true;
}

/// The radiance a ray that left the scene brings back: the environment's,
/// weighted by MIS against the light sampling of the vertex it left (as
/// emission_mis_weight does for emitters); a camera ray sees it only when it
/// is visible. Black without an environment.
template <FeatureSet F>
vec3 PathIntegrator::escaped_radiance(const Ray& ray, int depth, const PathBounce& prev) const {
  if constexpr ((F & feat::kEnvironment) != 0) {
    if (!lights_.has_environment() || (depth == 0 && !environment_visible_)) return vec3(0.0f);
    const EnvironmentLight& env = lights_.environment();
    const vec3 le = env.eval(ray.direction());
    if (!prev.nee || prev.delta) return le;
    const float light_pdf = lights_.p_environment() * environment_nee_pdf(env, ray.direction(), prev.n);
    return le * power_heuristic(1.0f, prev.pdf, float(cfg_.light_samples_per_point()), light_pdf);
  } else {
    (void)ray, (void)depth, (void)prev;
    return vec3(0.0f);
  }
}

/// Russian roulette from depth rr_depth on (0: never): false ends the path,
/// else beta is scaled by the survival probability. That probability is the
/// throughput (pbrt-v4), so a surviving path carries weight ~1; a floor on
/// the termination probability (pbrt-v3's 0.05) instead lets beta grow by
/// ρ/0.95 per bounce: infinite variance once ρ² > 0.95.
template <typename Sampler>
bool PathIntegrator::russian_roulette(Sampler& sampler, int depth, vec3& beta) const {
  if (cfg_.rr_depth <= 0 || depth + 1 < cfg_.rr_depth) return true;
  const float u = sampler.get1d();
  const float q = std::max(0.0f, 1.0f - max_component(beta));
  if (u < q) return false;
  beta /= 1.0f - q;
  return true;
}

/// One camera path's radiance. At each vertex: the emission the path found
/// there, weighted by MIS against the light sampling of the vertex before;
/// direct lighting; then a direction from the BSDF, and Russian roulette.
template <FeatureSet F, typename Sampler, typename Recorder>
vec3 PathIntegrator::radiance_path(Ray ray, Sampler& sampler, TraceCounters& c, Recorder& rec, FirstHit& first) const {
  const bool has_lights = ((F & feat::kAreaLights) != 0 && lights_.has_area()) ||
                          ((F & feat::kDeltaLights) != 0 && lights_.has_punctual()) ||
                          ((F & feat::kEnvironment) != 0 && lights_.has_environment());
  const float inv_n_light = 1.0f / float(cfg_.light_samples_per_point());
  vec3 L(0.0f);
  vec3 beta(1.0f);  // throughput
  PathBounce prev;  // how the path reached the current vertex: a camera ray carries no MIS weight

  for (int depth = 0;; ++depth) {  // depth = scattering events so far
    SurfaceHit hit;
    if (!intersect<F>(ray, hit, c)) {
      L += beta * escaped_radiance<F>(ray, depth, prev);
      if (depth == 0) first.opaque = (F & feat::kEnvironment) != 0 && lights_.has_environment() && environment_visible_;
      break;
    }
    const PathVertex v = make_vertex<F>(ray, hit);
    if (depth == 0) {
      first.hit = first.opaque = true;
      if (cfg_.aovs) {
        first.normal = v.sp.n;
        first.position = v.si.p + vec3(scene_.origin_in_file);  // the file's coordinates, as the camera key takes them
        first.depth = hit.t * glm::length(ray.direction());
      }
    }
    if (v.emits_towards_wo())
      L += beta * eval_emission<F>(scene_, *v.mat, v.sp) * emission_mis_weight<F>(v, ray, hit, prev);
    if (depth >= cfg_.max_depth) break;

    const Bsdf bsdf = make_bsdf<F>(scene_, *v.mat, v.sp);
    if (depth == 0 && cfg_.aovs) first.albedo = aov_albedo(bsdf);
    const bool nee = has_lights && (depth + 1 < cfg_.max_depth || cfg_.nee_at_max_depth);
    if (nee) L += beta * direct_lighting<F>(sampler, v, bsdf, c, rec) * inv_n_light;

    PathBounce next;
    if (!sample_bsdf<F>(sampler, v, bsdf, next)) break;
    next.nee = nee;
    next.n = v.sp.n;
    beta *= next.weight;
    prev = next;
    if (!russian_roulette(sampler, depth, beta)) break;
    if (!(max_component(beta) > 0.0f)) break;  // nothing left to carry

    ray = Ray(offset_ray_origin(v.si.p, v.si.p_error, v.sp.ng, next.wi), next.wi);
    ++c.bounce_rays;
    rec.on_bounce(ray);
  }
  return L;
}

/// Adds one camera sample's first hit to a pixel's AOV sums (aov_slot layout).
inline void add_first_hit(double* s, const FirstHit& f) {
  s[aov_slot::kSamples] += 1.0;
  if (!f.hit) return;
  s[aov_slot::kHits] += 1.0;
  for (int c = 0; c < 3; ++c) {
    s[aov_slot::kAlbedo + c] += f.albedo[c];
    s[aov_slot::kNormal + c] += f.normal[c];
    s[aov_slot::kPosition + c] += f.position[c];
  }
  s[aov_slot::kDepth] += f.depth;
}

template <FeatureSet F, typename Sampler, typename Recorder>
void PathIntegrator::render_tile_with(Sampler sampler, const Tile& tile, Film* film, TraceCounters& c, uint64_t first,
                                      uint64_t count, const uint32_t* counts, Recorder& rec) const {
  const int sx = cfg_.spp[0];
  const int sy = cfg_.spp[1];
  const uint64_t round = uint64_t(sx) * uint64_t(sy);
  const float inv_w = 1.0f / float(cfg_.width);
  const float inv_h = 1.0f / float(cfg_.height);
  const float clamp = cfg_.clamp;
  for (int y = tile.y0; y < tile.y1; ++y) {
    for (int x = tile.x0; x < tile.x1; ++x) {
      // Accumulate onto the pixel's running sums, in sample-index order: the
      // film after samples [0, N) then has the same bits however [0, N) was
      // split into passes (progressive rendering relies on it).
      FilmPixel acc;
      double* aov = nullptr;
      uint64_t begin = first, end = first + count;
      if constexpr (!Recorder::kRecords) {
        if (counts) {
          const uint64_t n = counts[size_t(y) * size_t(cfg_.width) + size_t(x)];
          if (n == 0) continue;
          begin = film->taken_at(x, y);
          end = begin + n;
        }
        acc = film->at(x, y);
        aov = film->aov_at(x, y);
      }
      for (uint64_t s = begin; s < end; ++s) {
        sampler.start_pixel_sample(glm::ivec2(x, y), s);
        // Jittered strata: sample s lands in stratum strata_[s mod X·Y]
        // (render/stratum_order.h), column stratum mod X, row stratum / X.
        const int stratum = strata_.empty() ? int(s % round) : int(strata_[size_t(s % round)]);
        const vec2 jitter = sampler.get_pixel2d();
        const float fx = (float(x) + (float(stratum % sx) + jitter.x) / float(sx)) * inv_w;
        const float fy = (float(y) + (float(stratum / sx) + jitter.y) / float(sy)) * inv_h;
        const Ray ray = camera_.generate_ray(fx, fy, aspect_, camera_tan_half_);
        ++c.camera_rays;
        rec.on_camera(ray);
        FirstHit first;
        vec3 L = radiance_path<F>(ray, sampler, c, rec, first);
        if (aov) add_first_hit(aov, first);
        if (!is_finite(L)) {  // last line of defence: never written, always counted
          ++c.nonfinite_samples;
          continue;
        }
        if (clamp > 0.0f) {
          const float m = max_component(L);
          if (m > clamp) L *= clamp / m;
        }
        acc.add(L, first.opaque);
      }
      if constexpr (!Recorder::kRecords) {
        film->at(x, y) = acc;
        film->taken_at(x, y) = uint32_t(end);
      }
    }
  }
}

}  // namespace tessera
