#pragma once
/// The path loop itself (PathIntegrator::radiance_path and render_tile_with),
/// included by path_integrator_variant.cpp, which instantiates it for one
/// render path per translation unit, and by path_integrator_record.cpp.
#include "shading/material_eval.h"
#include "render/path_integrator.h"
#include "sampling/sampler.h"
#include "sampling/warp.h"
#include "shading/shading_point.h"
#include "shading/surface_interaction.h"

namespace tessera {

template <FeatureSet F, typename Sampler, typename Recorder>
vec3 PathIntegrator::radiance_path(Ray ray, Sampler& sampler, TraceCounters& c, Recorder& rec) const {
  // A path without per-hit shading data shades exactly as the foundation's
  // Lambertian loop did: geometric normal, no vertex attribute, no texture.
  constexpr bool kShaded = (F & (feat::kShadingNormals | feat::kVertexColors | feat::kTextures | feat::kNormalMaps |
                                 feat::kSpecular | feat::kTransmission)) != 0;
  constexpr bool kArea = (F & feat::kAreaLights) != 0;
  constexpr bool kDelta = (F & feat::kDeltaLights) != 0;
  constexpr bool kMasked = (F & feat::kAlphaMask) != 0;
  const auto intersect = [&](Ray& r, SurfaceHit& h) {
    if constexpr (kMasked) return accel_.intersect(r, h, c, alpha_);
    else return accel_.intersect(r, h, c);
  };
  const auto occluded = [&](const Ray& r) {
    if constexpr (kMasked) return accel_.occluded(r, c, alpha_);
    else return accel_.occluded(r, c);
  };

  vec3 L(0.0f);
  vec3 beta(1.0f);
  const bool has_lights = (kArea && lights_.has_area()) || (kDelta && lights_.has_punctual());
  const int n_light = cfg_.light_samples_per_point();
  const float inv_n_light = 1.0f / float(n_light);
  float prev_bsdf_pdf = 0.0f;  // solid-angle pdf of the direction that led here
  bool prev_nee = false;       // whether the previous vertex sampled the lights
  bool prev_delta = false;     // whether that direction came from a delta lobe (no MIS)

  for (int depth = 0;; ++depth) {  // depth = scattering events so far
    SurfaceHit hit;
    if (!intersect(ray, hit)) break;  // no environment light
    const Instance& inst = scene_.instances[hit.instance];
    const Mesh& mesh = scene_.meshes[inst.mesh];
    const SurfaceInteraction si = make_interaction(mesh, inst, hit);
    const Material& mat = scene_.materials[si.material];
    const vec3 wo = -ray.direction();
    const float cos_o = glm::dot(si.ng, wo);

    ShadingPoint sp;
    if constexpr (kShaded) {
      sp = make_shading_point<F>(scene_, mesh, inst, hit, si, wo, mat);
    } else {
      sp.front = cos_o >= 0.0f;
      sp.ng = sp.n = sp.front ? si.ng : -si.ng;  // two-sided Lambertian: the normal facing the viewer
    }

    // Emitters are one-sided unless their material is doubleSided.
    if (mat.emissive() && (cos_o > 0.0f || (mat.double_sided && cos_o < 0.0f))) {
      float w = 1.0f;
      if constexpr (kArea) {
        if (prev_nee && !prev_delta) {
          const float dist2 = hit.t * hit.t * glm::dot(ray.direction(), ray.direction());
          const float light_pdf = lights_.pdf_area(hit.instance, hit.prim) * dist2 / std::abs(cos_o);
          w = power_heuristic(1.0f, prev_bsdf_pdf, float(n_light), light_pdf);
        }
      }
      L += beta * eval_emission<F>(scene_, mat, sp) * w;
    }
    if (depth >= cfg_.max_depth) break;

    const Bsdf bsdf = make_bsdf<F>(scene_, mat, sp);
    [[maybe_unused]] const vec3 wo_l = kShaded ? sp.to_local(wo) : vec3(0.0f);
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
          LightChoice ch;
          if constexpr (kDelta) ch = lights_.choose(u_sel);
          else ch.u = u_sel;

          vec3 wi, li;
          float light_pdf;
          bool delta;
          Ray shadow;
          if (ch.area) {
            if constexpr (!kArea) {
              continue;
            } else {
              const AreaSample ls = lights_.area().sample(ch.u, glm::min(u, vec2(kOneMinusEpsilon)));
              const vec3 to_light = ls.p - si.p;
              const float dist2 = glm::dot(to_light, to_light);
              if (!(dist2 > 0.0f)) continue;
              wi = to_light / std::sqrt(dist2);
              float cos_l = -glm::dot(ls.normal, wi);
              if (ls.two_sided) cos_l = std::abs(cos_l);
              if (cos_l <= 0.0f) continue;
              li = ls.radiance;
              if constexpr ((F & (feat::kTextures | feat::kAlphaMask)) != 0) {
                const Instance& l_inst = scene_.instances[ls.instance];
                const Mesh& l_mesh = scene_.meshes[l_inst.mesh];
                if constexpr (kMasked) {
                  if (l_mesh.alpha_masked && !alpha_.accept(l_inst.mesh, ls.prim, ls.b1, ls.b2)) continue;
                }
                if constexpr ((F & feat::kTextures) != 0) {
                  const Material& l_mat = scene_.materials[l_mesh.triangle_material[ls.prim]];
                  if (l_mat.emissive_tex.used()) {
                    const uvec3 v = l_mesh.triangles[ls.prim];
                    const std::vector<vec2>& uv = l_mesh.uv[l_mat.emissive_tex.texcoord];
                    ShadingPoint lsp;
                    if (!uv.empty())
                      lsp.uv[l_mat.emissive_tex.texcoord] =
                          (1.0f - ls.b1 - ls.b2) * uv[v.x] + ls.b1 * uv[v.y] + ls.b2 * uv[v.z];
                    li = eval_emission<F>(scene_, l_mat, lsp);
                  }
                }
              }
              light_pdf = ch.prob * ls.pdf_area * dist2 / cos_l;  // solid angle
              delta = false;
              // Both ends leave their surface by their error bounds, so the shadow
              // ray stops short of the light without a fixed epsilon.
              const vec3 o = offset_ray_origin(si.p, si.p_error, sp.ng, wi);
              const vec3 target = offset_ray_origin(ls.p, ls.p_error, ls.normal, -wi);
              shadow = Ray(o, target - o, 1.0f);
            }
          } else {
            if constexpr (!kDelta) {
              continue;
            } else {
              const PunctualLight& pl = lights_.punctual()[ch.punctual];
              PunctualSample ps;
              if (!sample_punctual(pl, si.p, ps)) continue;
              wi = ps.wi;
              li = ps.li;
              light_pdf = ch.prob;  // discrete: a delta light has no solid-angle density
              delta = true;
              const vec3 o = offset_ray_origin(si.p, si.p_error, sp.ng, wi);
              shadow = std::isinf(ps.dist) ? Ray(o, wi) : Ray(o, pl.position - o, 1.0f);
            }
          }
          if (!(light_pdf > 0.0f)) continue;

          vec3 f;
          float cos_s, bsdf_pdf;
          if constexpr (!kShaded) {
            cos_s = glm::dot(sp.n, wi);
            if (cos_s <= 0.0f) continue;
            f = bsdf.albedo * kInvPi;
            bsdf_pdf = cos_s * kInvPi;
          } else {
            const vec3 wl = sp.to_local(wi);
            // The shading and geometric normals must agree on wi's side.
            if (wl.z * glm::dot(sp.ng, wi) <= 0.0f) continue;
            f = bsdf.eval(wo_l, wl);
            if (!(max_component(f) > 0.0f)) continue;
            cos_s = std::abs(wl.z);
            bsdf_pdf = delta ? 0.0f : bsdf.pdf(wo_l, wl);
          }
          ++c.shadow_rays;
          rec.on_shadow(shadow);
          if (occluded(shadow)) continue;
          const float w = delta ? 1.0f : power_heuristic(float(n_light), light_pdf, 1.0f, bsdf_pdf);
          Ld += f * li * (cos_s * w / light_pdf);
        }
      }
      L += beta * Ld * inv_n_light;
    }

    vec3 wi;
    if constexpr (!kShaded) {
      // BSDF sampling: cosine-weighted, so f·cos/pdf is the albedo.
      const vec2 ub = sampler.get2d();
      vec3 t, b;
      make_onb(sp.n, t, b);
      const vec3 local = sample_cosine_hemisphere(ub);
      wi = glm::normalize(local.x * t + local.y * b + local.z * sp.n);
      const float cos_i = glm::dot(wi, sp.n);
      if (!(cos_i > 0.0f)) break;
      beta *= bsdf.albedo;
      prev_bsdf_pdf = cos_i * kInvPi;
      prev_delta = false;
    } else {
      const float u_lobe = bsdf.needs_lobe_choice() ? sampler.get1d() : 0.0f;
      const vec2 ub = sampler.get2d();
      BsdfSample bs;
      if (!bsdf.sample(wo_l, u_lobe, ub, bs)) break;
      wi = glm::normalize(sp.to_world(bs.wi));
      // Reflection stays on wo's geometric side, transmission crosses it.
      const float side = glm::dot(sp.ng, wi);
      if (bs.transmit ? !(side < 0.0f) : !(side > 0.0f)) break;
      beta *= bs.weight;
      prev_bsdf_pdf = bs.pdf;
      prev_delta = bs.delta;
    }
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

    ray = Ray(offset_ray_origin(si.p, si.p_error, sp.ng, wi), wi);
    ++c.bounce_rays;
    rec.on_bounce(ray);
  }
  return L;
}

template <FeatureSet F, typename Sampler, typename Recorder>
void PathIntegrator::render_tile_with(Sampler sampler, const Tile& tile, Film* film, TraceCounters& c, uint64_t first,
                                      uint64_t count, Recorder& rec) const {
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
      FilmPixel acc;
      if constexpr (!Recorder::kRecords) acc = film->at(x, y);
      for (uint64_t s = first; s < first + count; ++s) {
        sampler.start_pixel_sample(glm::ivec2(x, y), s);
        // Jittered strata: sample s lands in stratum (s mod X, (s / X) mod Y).
        const int stratum = int(s % uint64_t(sx * sy));
        const vec2 jitter = sampler.get_pixel2d();
        const float fx = (float(x) + (float(stratum % sx) + jitter.x) / float(sx)) * inv_w;
        const float fy = (float(y) + (float(stratum / sx) + jitter.y) / float(sy)) * inv_h;
        const Ray ray = scene_.camera.generate_ray(fx, fy, aspect_);
        ++c.camera_rays;
        rec.on_camera(ray);
        vec3 L = radiance_path<F>(ray, sampler, c, rec);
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
      if constexpr (!Recorder::kRecords) film->at(x, y) = acc;
    }
  }
}

}  // namespace tessera
