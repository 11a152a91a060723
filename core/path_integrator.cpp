#include "path_integrator.h"

#include "denormals.h"
#include "sampler.h"
#include "sampling.h"
#include "surface_interaction.h"

namespace tessera {

PathIntegrator::PathIntegrator(const Scene& scene, const Accel& accel, const AreaLights& lights, const RenderConfig& cfg)
    : scene_(scene), accel_(accel), lights_(lights), cfg_(cfg), aspect_(float(cfg.width) / float(cfg.height)) {
  const SamplerSetup setup{cfg_.sampler, cfg_.seed, cfg_.width, cfg_.height};
  with_sampler(setup, [&](auto& prototype) {
    tile_fn_ = [this, prototype](const Tile& tile, Film& film, TraceCounters& c, uint64_t first, uint64_t count) {
      render_tile_with(prototype, tile, film, c, first, count);
    };
  });
}

template <typename Sampler>
vec3 PathIntegrator::radiance(Ray ray, Sampler& sampler, TraceCounters& c) const {
  vec3 L(0.0f);
  vec3 beta(1.0f);
  const bool has_lights = !lights_.empty();
  const int n_light = cfg_.light_samples_per_point();
  const float inv_n_light = 1.0f / float(n_light);
  float prev_bsdf_pdf = 0.0f;  // solid-angle pdf of the direction that led here
  bool prev_nee = false;       // whether the previous vertex sampled the lights

  for (int depth = 0;; ++depth) {  // depth = scattering events so far
    SurfaceHit hit;
    if (!accel_.intersect(ray, hit, c)) break;  // no environment light
    const Instance& inst = scene_.instances[hit.instance];
    const SurfaceInteraction si = make_interaction(scene_.meshes[inst.mesh], inst, hit);
    const Material& mat = scene_.materials[si.material];
    const vec3 wo = -ray.direction();
    const float cos_o = glm::dot(si.ng, wo);

    if (mat.emissive() && cos_o > 0.0f) {  // one-sided emitters
      float w = 1.0f;
      if (prev_nee) {
        const float dist2 = hit.t * hit.t * glm::dot(ray.direction(), ray.direction());
        const float light_pdf = lights_.pdf_area(hit.instance, hit.prim) * dist2 / cos_o;
        w = power_heuristic(1.0f, prev_bsdf_pdf, float(n_light), light_pdf);
      }
      L += beta * mat.emission * w;
    }
    if (depth >= cfg_.max_depth) break;

    // Two-sided Lambertian: shade with the normal facing the viewer.
    const vec3 n = cos_o >= 0.0f ? si.ng : -si.ng;
    const vec3 f = mat.base_color * kInvPi;
    const bool do_nee = has_lights && (depth + 1 < cfg_.max_depth || cfg_.nee_at_max_depth);

    if (do_nee) {
      const int nx = cfg_.light_samples[0];
      const int ny = cfg_.light_samples[1];
      vec3 Ld(0.0f);
      for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
          const vec2 u2 = sampler.get2d();
          const float u_sel = sampler.get1d();
          const vec2 u((float(i) + u2.x) / float(nx), (float(j) + u2.y) / float(ny));
          const LightSample ls = lights_.sample(u_sel, glm::min(u, vec2(kOneMinusEpsilon)));
          const vec3 to_light = ls.p - si.p;
          const float dist2 = glm::dot(to_light, to_light);
          if (!(dist2 > 0.0f)) continue;
          const vec3 wi = to_light / std::sqrt(dist2);
          const float cos_s = glm::dot(n, wi);
          const float cos_l = -glm::dot(ls.normal, wi);
          if (cos_s <= 0.0f || cos_l <= 0.0f) continue;
          // Both ends leave their surface by their error bounds, so the shadow
          // ray stops short of the light without a fixed epsilon.
          const vec3 o = offset_ray_origin(si.p, si.p_error, n, wi);
          const vec3 target = offset_ray_origin(ls.p, ls.p_error, ls.normal, -wi);
          Ray shadow(o, target - o, 1.0f);
          ++c.shadow_rays;
          if (accel_.occluded(shadow, c)) continue;
          const float light_pdf = ls.pdf_area * dist2 / cos_l;  // solid angle
          if (!(light_pdf > 0.0f)) continue;  // underflow: nothing to divide by
          const float bsdf_pdf = cos_s * kInvPi;
          const float w = power_heuristic(float(n_light), light_pdf, 1.0f, bsdf_pdf);
          Ld += f * ls.radiance * (cos_s * w / light_pdf);
        }
      }
      L += beta * Ld * inv_n_light;
    }

    // BSDF sampling: cosine-weighted, so f·cos/pdf is the albedo.
    const vec2 ub = sampler.get2d();
    vec3 t, b;
    make_onb(n, t, b);
    const vec3 local = sample_cosine_hemisphere(ub);
    const vec3 wi = glm::normalize(local.x * t + local.y * b + local.z * n);
    const float cos_i = glm::dot(wi, n);
    if (!(cos_i > 0.0f)) break;
    beta *= mat.base_color;
    prev_bsdf_pdf = cos_i * kInvPi;
    prev_nee = do_nee;

    if (cfg_.rr_depth > 0 && depth + 1 >= cfg_.rr_depth) {
      const float u_rr = sampler.get1d();
      // Survival probability = the throughput (pbrt-v4), so a surviving path
      // carries weight ~1. A floor on q (pbrt-v3's 0.05) instead lets beta
      // grow by ρ/0.95 per bounce: infinite variance once ρ² > 0.95.
      const float q = std::max(0.0f, 1.0f - max_component(beta));
      if (u_rr < q) break;
      beta /= 1.0f - q;
    }
    if (!(max_component(beta) > 0.0f)) break;

    ray = Ray(offset_ray_origin(si.p, si.p_error, n, wi), wi);
    ++c.bounce_rays;
  }
  return L;
}

template <typename Sampler>
void PathIntegrator::render_tile_with(Sampler sampler, const Tile& tile, Film& film, TraceCounters& c, uint64_t first,
                                      uint64_t count) const {
  const int sx = cfg_.spp[0];
  const int sy = cfg_.spp[1];
  const float inv_w = 1.0f / float(cfg_.width);
  const float inv_h = 1.0f / float(cfg_.height);
  const float clamp = cfg_.clamp;
  for (int y = tile.y0; y < tile.y1; ++y) {
    for (int x = tile.x0; x < tile.x1; ++x) {
      // Accumulate onto the pixel's running sums, in sample-index order: the
      // film after samples [0, N) then has the same bits however [0, N) was
      // split into passes (progressive rendering relies on it).
      FilmPixel acc = film.at(x, y);
      for (uint64_t s = first; s < first + count; ++s) {
        sampler.start_pixel_sample(glm::ivec2(x, y), s);
        // Jittered strata: sample s lands in stratum (s mod X, (s / X) mod Y).
        const int stratum = int(s % uint64_t(sx * sy));
        const vec2 jitter = sampler.get_pixel2d();
        const float fx = (float(x) + (float(stratum % sx) + jitter.x) / float(sx)) * inv_w;
        const float fy = (float(y) + (float(stratum / sx) + jitter.y) / float(sy)) * inv_h;
        const Ray ray = scene_.camera.generate_ray(fx, fy, aspect_);
        ++c.camera_rays;
        vec3 L = radiance(ray, sampler, c);
        if (!is_finite(L)) {  // last line of defence: never written, always counted
          ++c.nonfinite_samples;
          continue;
        }
        if (clamp > 0.0f) {
          const float m = max_component(L);
          if (m > clamp) L *= clamp / m;
        }
        acc.add(L);
      }
      film.at(x, y) = acc;
    }
  }
}

void PathIntegrator::render_tile(const Tile& tile, Film& film, TraceCounters& counters, uint64_t first_sample,
                                 uint64_t count) const {
  DenormalsOff denormals_off;
  tile_fn_(tile, film, counters, first_sample, count);
}

}  // namespace tessera
