// Shading cases: the furnace's geometric series at stiff albedos and deep
// paths, and a tiny, very bright light against the plain one.
#include "lab/stability_cases.h"
#include "lab/stability_format.h"
#include "lab/stability_scenes.h"

namespace tessera::stability {

double furnace_expected(double albedo, int depth, double le) {
  double sum = 0.0, term = le;
  for (int k = 0; k <= depth; ++k, term *= albedo) sum += term;
  return sum;
}

FurnaceResult furnace(float albedo, const RenderConfig& cfg) {
  const float le = 1.0f;
  const RenderOutcome o = render(furnace_box(albedo, le), cfg);
  FurnaceResult r;
  r.albedo = albedo;
  r.depth = cfg.max_depth;
  r.rr_depth = cfg.rr_depth;
  double mean = 0.0, var = 0.0;
  for (const FilmPixel& p : o.film.pixels()) {
    mean += p.mean(1);
    var += p.variance_of_mean(1);
  }
  const double n = double(o.film.pixels().size());
  r.mean = mean / n;
  r.expected = furnace_expected(albedo, cfg.max_depth, le);
  r.rel_err = rel_diff(r.mean, r.expected);
  r.rel_se = std::sqrt(var) / n / r.expected;
  r.samples = uint64_t(n) * uint64_t(cfg.samples_per_pixel());
  r.nonfinite = o.nonfinite();
  r.seconds = o.stats.render_seconds;
  return r;
}

FurnaceResult furnace(float albedo, int depth, int rr_depth, int size, int spp, int threads) {
  RenderConfig cfg;
  cfg.width = size;
  cfg.height = size;
  cfg.spp = {spp, spp};
  cfg.max_depth = depth;
  cfg.rr_depth = rr_depth;
  cfg.threads = threads;
  cfg.tile_size = 16;
  return furnace(albedo, cfg);
}

FurnaceResult furnace_fixed_depth(float albedo, int depth) {
  RenderConfig cfg;
  cfg.width = cfg.height = 32;
  cfg.spp = {3, 3};
  cfg.max_depth = depth;
  cfg.threads = 2;
  cfg.tile_size = 16;
  if (depth > 10) cfg.sampler = SamplerType::Independent;
  return furnace(albedo, cfg);
}

FurnaceResult furnace_roulette(float albedo, int depth) {
  // With survival = throughput every surviving path carries weight ~1, so a
  // sample is ~Le·(path length): relative deviation ~0.7 (ρ = 0.5) … 1 (0.99),
  // 0.57 at 0.999 (truncated at 1000). Samples for a standard error ~0.15%.
  RenderConfig cfg;
  cfg.width = cfg.height = 64;
  cfg.spp = albedo >= 0.999f ? std::array<int, 2>{6, 6}
          : albedo >= 0.99f  ? std::array<int, 2>{11, 10}
          : albedo >= 0.9f   ? std::array<int, 2>{10, 10}
                             : std::array<int, 2>{8, 7};
  cfg.max_depth = depth;
  cfg.rr_depth = 5;
  cfg.threads = 2;
  cfg.tile_size = 16;
  cfg.sampler = SamplerType::Independent;
  return furnace(albedo, cfg);
}

Row FurnaceResult::row() const {
  return {"furnace, albedo " + num(albedo) + ", max_depth " + std::to_string(depth) +
              (rr_depth > 0 ? ", Russian roulette from depth " + std::to_string(rr_depth) : ", no Russian roulette"),
          "within 0.5% of the closed form",
          num(mean, 6) + " vs " + num(expected, 6) + ": " + pct(rel_err, 3) + " off (standard error " + pct(rel_se, 3) +
              ", " + count(samples) + " samples), " + count(nonfinite) + " non-finite",
          pass()};
}

TinyLightResult tiny_light(const CornellSettings& s, float factor) {
  const Scene plain = cornell_bunny(s.scene_dir);
  Scene tiny = plain, small = plain;
  shrink_light(tiny, light_instance(tiny), factor);
  shrink_light(small, light_instance(small), 1e-2f);
  RenderConfig cfg = s.config();
  RenderConfig direct = cfg;
  direct.max_depth = 0;
  const RenderOutcome seen = render(plain, direct);  // which pixels see the plain light itself
  const RenderOutcome outcomes[3] = {render(plain, cfg), render(tiny, cfg), render(small, cfg)};
  double sum[3] = {0.0, 0.0, 0.0};
  size_t kept = 0;
  const auto& px = seen.film.pixels();
  for (size_t i = 0; i < px.size(); ++i) {
    if (px[i].sum[0] + px[i].sum[1] + px[i].sum[2] > 0.0) continue;
    for (int k = 0; k < 3; ++k) {
      const FilmPixel& p = outcomes[k].film.pixels()[i];
      sum[k] += luminance(vec3(p.mean(0), p.mean(1), p.mean(2)));
    }
    ++kept;
  }
  TinyLightResult r;
  r.factor = factor;
  const double n = kept ? double(kept) : 1.0;
  r.plain = sum[0] / n;
  r.mean = sum[1] / n;
  r.small = sum[2] / n;
  r.diff = rel_diff(r.mean, r.plain);
  r.diff_small = rel_diff(r.mean, r.small);
  r.masked_fraction = 1.0 - double(kept) / double(px.size());
  for (const RenderOutcome& o : outcomes) r.nonfinite += o.nonfinite();
  return r;
}

Row TinyLightResult::row() const {
  return {"tiny bright light (" + sci(factor) + " the size, " + sci(1.0 / (double(factor) * factor)) +
              "× the radiance, same power) vs the plain light",
          "means within 1% (and within 0.25% of a 1e-2-size light: the same point source)",
          "mean " + num(mean) + " vs " + num(plain) + ": " + pct(diff, 2) + " off; vs the 1e-2 light " + num(small) +
              ": " + pct(diff_small, 3) + " off (" + pct(masked_fraction, 1) +
              " of pixels, those seeing the plain light itself, left out); " + count(nonfinite) + " non-finite",
          pass()};
}

}  // namespace tessera::stability
