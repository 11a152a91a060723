// Limits: extreme depths, sample counts, sample indices and dimensions,
// image sizes and thread counts.
#include "accel/accel.h"
#include "lights/area_lights.h"
#include "render/path_integrator.h"
#include "sampling/sampler.h"
#include "lab/stability_cases.h"
#include "lab/stability_format.h"
#include "lab/stability_scenes.h"

#include <sys/resource.h>

#include <cstring>

namespace tessera::stability {
namespace {

RenderConfig furnace_config(int width, int height, std::array<int, 2> spp, int depth, int threads = 2) {
  RenderConfig cfg;
  cfg.width = width;
  cfg.height = height;
  cfg.spp = spp;
  cfg.max_depth = depth;
  cfg.threads = threads;
  cfg.tile_size = 16;
  return cfg;
}

/// Within 0.5%, and within 4 standard errors where the noise is larger.
bool furnace_ok(const FurnaceResult& f) {
  return f.nonfinite == 0 && f.rel_err <= std::max(0.005, 4.0 * f.rel_se);
}

std::string furnace_figure(const FurnaceResult& f) {
  return num(f.mean, 6) + " vs " + num(f.expected, 6) + " (" + pct(f.rel_err, 3) + " off, standard error " +
         pct(f.rel_se, 3) + "), " + count(f.nonfinite) + " non-finite";
}

double peak_rss_bytes() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) * 1024.0;  // kilobytes on Linux
}

}  // namespace

std::vector<LimitResult> depth_limits() {
  std::vector<LimitResult> out;
  struct C {
    float albedo;
    int depth;
  };
  for (const C c : {C{0.5f, 0}, C{0.5f, 1}, C{0.5f, 10000}, C{0.9f, 10000}}) {
    const FurnaceResult f = furnace(c.albedo, furnace_config(16, 16, {2, 2}, c.depth));
    out.push_back({"max_depth " + std::to_string(c.depth) + " (furnace, albedo " + num(c.albedo) + ")",
                   "closed form, 0 non-finite", furnace_figure(f), furnace_ok(f)});
  }
  return out;
}

LimitResult spp_on_one_pixel(int log2_spp) {
  const int sx = 1 << ((log2_spp + 1) / 2), sy = 1 << (log2_spp / 2);
  const FurnaceResult f = furnace(0.5f, furnace_config(1, 1, {sx, sy}, 1, 1));
  return {"spp 2^" + std::to_string(log2_spp) + " on a 1x1 image (furnace, depth 1)", "closed form, 0 non-finite",
          count(f.samples) + " samples: " + furnace_figure(f),
          furnace_ok(f) && f.samples == (uint64_t(1) << log2_spp)};
}

LimitResult sample_index_wrap() {
  // A sampler that wrapped its index at 2^32 would give sample 2^32 + k the
  // values of sample k. Also render a tile whose sample range straddles 2^32.
  constexpr uint64_t k2_32 = uint64_t(1) << 32;
  constexpr int kSamples = 256, kDims = 24;
  uint64_t repeats = 0, checked = 0;
  for (SamplerType type : {SamplerType::HaltonOwen, SamplerType::HaltonPermute, SamplerType::HaltonNone,
                           SamplerType::Independent}) {
    const SamplerSetup setup{type, 0, 64, 64};
    with_sampler(setup, [&](auto& sampler) {
      for (int k = 0; k < kSamples; ++k) {
        float lo[kDims], hi[kDims];
        for (uint64_t base : {uint64_t(0), k2_32}) {
          sampler.start_pixel_sample(glm::ivec2(5, 9), base + uint64_t(k));
          float* out = base ? hi : lo;
          const vec2 pix = sampler.get_pixel2d();
          out[0] = pix.x;
          out[1] = pix.y;
          for (int d = 2; d < kDims; ++d) out[d] = sampler.get1d();
        }
        ++checked;
        repeats += std::memcmp(lo, hi, sizeof lo) == 0;
      }
    });
  }
  const Scene scene = furnace_box(0.5f, 1.0f);
  RenderConfig cfg = furnace_config(4, 4, {4, 4}, 3, 1);
  const Accel accel(scene, cfg.tlas);
  const AreaLights lights(scene);
  const PathIntegrator integrator(scene, accel, lights, cfg);
  Film film(cfg.width, cfg.height);
  TraceCounters c;
  integrator.render_tile(Tile{0, 0, 4, 4}, film, c, k2_32 - 32, 64);
  const double mean = film.mean_rgb().y;
  const double expected = furnace_expected(0.5, 3, 1.0);
  const bool render_ok = c.nonfinite_samples == 0 && rel_diff(mean, expected) < 0.02;
  return {"sample indices past 2^32 (every sampler)", "no wrap or repeat; a tile rendered across 2^32 is right",
          count(repeats) + " of " + count(checked) + " samples 2^32+k equal to sample k; samples 2^32−32 … 2^32+31: mean " +
              num(mean, 5) + " vs " + num(expected, 5) + ", " + count(c.nonfinite_samples) + " non-finite",
          repeats == 0 && render_ok};
}

LimitResult deep_dimensions() {
  // pbrt wraps dimension 1000 (past its prime table) back to 2, repeating
  // earlier dimensions; these must be fresh, uniform and uncorrelated.
  constexpr int kSamples = 2048, kDims = 1200, kLow = 2, kDeep = kPrimeTableSize;
  double worst_mean = 0.0, worst_corr = 0.0;
  bool in_range = true;
  for (SamplerType type : {SamplerType::HaltonOwen, SamplerType::HaltonPermute, SamplerType::HaltonNone,
                           SamplerType::Independent}) {
    const SamplerSetup setup{type, 7, 16, 16};
    std::vector<float> v(size_t(kSamples) * kDims);
    with_sampler(setup, [&](auto& sampler) {
      for (int s = 0; s < kSamples; ++s) {
        sampler.start_pixel_sample(glm::ivec2(3, 4), uint64_t(s));
        for (int d = 2; d < kDims; ++d) v[size_t(s) * kDims + size_t(d)] = sampler.get1d();
      }
    });
    for (float x : v) in_range &= x >= 0.0f && x < 1.0f;
    for (int j = 0; j < kDims - kDeep; ++j) {
      double m_deep = 0, m_low = 0, sxy = 0, sxx = 0, syy = 0;
      for (int s = 0; s < kSamples; ++s) {
        m_deep += v[size_t(s) * kDims + size_t(kDeep + j)];
        m_low += v[size_t(s) * kDims + size_t(kLow + j)];
      }
      m_deep /= kSamples;
      m_low /= kSamples;
      for (int s = 0; s < kSamples; ++s) {
        const double x = v[size_t(s) * kDims + size_t(kDeep + j)] - m_deep;
        const double y = v[size_t(s) * kDims + size_t(kLow + j)] - m_low;
        sxy += x * y;
        sxx += x * x;
        syy += y * y;
      }
      worst_mean = std::max(worst_mean, std::abs(m_deep - 0.5));
      worst_corr = std::max(worst_corr, std::abs(sxy / std::sqrt(sxx * syy)));
    }
  }
  // 2048 uniform samples: the mean's standard error is 0.0064 and a
  // correlation's 0.022; the bounds are ~5σ.
  return {"sample dimensions past the prime table (1000 … 1199, every sampler)",
          "in [0,1), uniform, uncorrelated with dimensions 2 … 201",
          std::string(in_range ? "all in [0,1)" : "OUT OF RANGE") + "; worst |mean − 0.5| " + num(worst_mean, 3) +
              ", worst |correlation| " + num(worst_corr, 3),
          in_range && worst_mean < 0.032 && worst_corr < 0.11};
}

std::vector<LimitResult> image_sizes() {
  std::vector<LimitResult> out;
  for (const auto& [w, h] : {std::pair{1, 1}, {7, 7}, {1, 7}, {7, 1}, {8192, 1}, {1, 8192}}) {
    RenderConfig cfg = furnace_config(w, h, {2, 2}, 2);
    cfg.tile_size = 256;  // a 8192-pixel row in 32 tiles, not 512
    const RenderOutcome o = render(furnace_box(0.5f, 1.0f), cfg);
    bool all_filled = o.film.width() == w && o.film.height() == h;
    for (const FilmPixel& p : o.film.pixels()) all_filled &= p.n == 4 && std::isfinite(p.sum[1]);
    double var = 0.0;
    for (const FilmPixel& p : o.film.pixels()) var += p.variance_of_mean(1);
    const double n = double(o.film.pixels().size());
    const double expected = furnace_expected(0.5, 2, 1.0);
    const double err = rel_diff(o.mean.y, expected), se = std::sqrt(var) / n / expected;
    out.push_back({"image " + std::to_string(w) + "x" + std::to_string(h) + " (furnace)",
                   "every pixel rendered, finite, closed form",
                   std::string(all_filled ? "all pixels 4 samples" : "MISSING pixels") + ", mean " + num(o.mean.y, 5) +
                       " vs " + num(expected, 5) + " (" + pct(err, 2) + " off, standard error " + pct(se, 2) + ")",
                   all_filled && o.nonfinite() == 0 && err <= std::max(0.005, 4.0 * se)});
  }
  return out;
}

LimitResult threads_over_tiles() {
  const Scene scene = furnace_box(0.5f, 1.0f);
  bool identical = true;
  std::string fig;
  for (const auto& [size, tile, threads] : {std::tuple{8, 32, 8}, {40, 8, 64}}) {
    RenderConfig cfg = furnace_config(size, size, {2, 2}, 3, 1);
    cfg.tile_size = tile;
    const RenderOutcome one = render(scene, cfg);
    cfg.threads = threads;
    const RenderOutcome many = render(scene, cfg);
    const auto& a = one.film.pixels();
    const auto& b = many.film.pixels();
    bool same = a.size() == b.size();
    for (size_t i = 0; same && i < a.size(); ++i) same = std::memcmp(a[i].sum, b[i].sum, sizeof a[i].sum) == 0;
    identical &= same && many.nonfinite() == 0;
    fig += (fig.empty() ? "" : "; ") + std::to_string(threads) + " threads on " + std::to_string(many.stats.tiles) +
           " tile" + (many.stats.tiles == 1 ? "" : "s") + ": " + (same ? "same image" : "DIFFERENT image") + ", " +
           std::to_string(many.stats.threads_used) + " threads used";
  }
  return {"more threads than tiles", "same image as 1 thread", fig, identical};
}

LimitResult big_image(int n) {
  const double rss_before = peak_rss_bytes();
  RenderConfig cfg = furnace_config(n, n, {1, 1}, 1);
  cfg.sampler = SamplerType::Independent;  // memory is the point here, not sample quality
  cfg.tile_size = 64;
  const RenderOutcome o = render(furnace_box(0.5f, 1.0f), cfg);
  const double rss = peak_rss_bytes();
  const double film_bytes = double(n) * double(n) * double(Film::bytes_per_pixel());
  const double expected = furnace_expected(0.5, 1, 1.0);
  const double err = rel_diff(o.mean.y, expected);
  // Bounded: the film plus a fixed overhead, nothing per sample or per tile.
  const bool bounded = rss <= film_bytes + 512.0 * (1 << 20);
  return {"image " + std::to_string(n) + "x" + std::to_string(n) + " at 1 spp (furnace, depth 1, independent sampler)",
          "bounded memory (film + < 512 MB), closed form",
          "peak RSS " + num(rss / double(1 << 30), 3) + " GiB (before: " + num(rss_before / double(1 << 30), 3) +
              " GiB; film " + num(film_bytes / double(1 << 30), 3) + " GiB = " + std::to_string(Film::bytes_per_pixel()) +
              " B/pixel), " + num(o.stats.render_seconds, 3) + " s render; mean " + num(o.mean.y, 5) + " vs " +
              num(expected, 5) + " (" + pct(err, 3) + " off), " + count(o.nonfinite()) + " non-finite",
          bounded && o.nonfinite() == 0 && err <= 0.005};
}

}  // namespace tessera::stability
