#include "sampler_bench.h"

#include "arena_pool.h"
#include "gltf_loader.h"
#include "renderer.h"
#include "sampler.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace tessera::bench {
namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Everything drawn is summed into this, so the compiler cannot drop the work.
volatile float g_sink = 0.0f;

enum class Pattern { Path, OneD, Start };

/// Nanoseconds per dimension (per start for Pattern::Start) over a tile of
/// pixels, spp samples each.
template <typename S>
double time_pattern(S sampler, const SamplerTimingOptions& opt, Pattern pattern) {
  float sum = 0.0f;
  uint64_t units = 0;
  const auto t0 = Clock::now();
  for (int y = 0; y < opt.tile; ++y) {
    for (int x = 0; x < opt.tile; ++x) {
      for (int s = 0; s < opt.samples_per_pixel; ++s) {
        sampler.start_pixel_sample(glm::ivec2(x + 100, y + 100), uint64_t(s));
        const glm::vec2 p = sampler.get_pixel2d();
        sum += p.x + p.y;
        if (pattern == Pattern::Start) {
          ++units;
          continue;
        }
        int used = 0;
        if (pattern == Pattern::Path) {
          for (; used + 5 <= opt.dims; used += 5) {  // light (2D), light pick (1D), BSDF (2D)
            const glm::vec2 a = sampler.get2d();
            const float b = sampler.get1d();
            const glm::vec2 c = sampler.get2d();
            sum += a.x + a.y + b + c.x + c.y;
          }
        }
        for (; used < opt.dims; ++used) sum += sampler.get1d();
        units += uint64_t(opt.dims) + 2;  // the film offset counts as two dimensions
      }
    }
  }
  const double ns = std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
  g_sink = g_sink + sum;
  return ns / double(units);
}

}  // namespace

std::vector<SamplerTiming> time_samplers(const std::vector<SamplerType>& types, const SamplerTimingOptions& opt) {
  if (opt.rounds < 1 || opt.dims < 1 || opt.samples_per_pixel < 1 || opt.tile < 1)
    throw std::invalid_argument("time_samplers: rounds, dims, spp and tile must be positive");
  std::vector<SamplerTiming> out(types.size());
  std::vector<std::vector<double>> one_d(types.size()), start(types.size());
  for (size_t i = 0; i < types.size(); ++i) out[i].type = types[i];
  // One untimed pass builds any per-seed tables and warms the caches.
  for (SamplerType type : types)
    with_sampler(SamplerSetup{type, opt.seed, 500, 500},
                 [&](auto& s) { (void)time_pattern(s, opt, Pattern::Path); });
  for (int r = 0; r < opt.rounds; ++r) {
    for (size_t i = 0; i < types.size(); ++i) {
      with_sampler(SamplerSetup{types[i], opt.seed, 500, 500}, [&](auto& s) {
        out[i].path_runs.push_back(time_pattern(s, opt, Pattern::Path));
        one_d[i].push_back(time_pattern(s, opt, Pattern::OneD));
        start[i].push_back(time_pattern(s, opt, Pattern::Start));
      });
    }
  }
  for (size_t i = 0; i < types.size(); ++i) {
    out[i].ns_per_dim_path = median(out[i].path_runs);
    out[i].ns_per_dim_1d = median(one_d[i]);
    out[i].ns_per_start = median(start[i]);
  }
  return out;
}

std::vector<RenderTiming> time_renders(const std::string& scene_path, const RenderConfig& base,
                                       const std::vector<SamplerType>& types, int rounds) {
  if (rounds < 1) throw std::invalid_argument("time_renders: rounds must be positive");
  LoadOptions lo;
  lo.scene_index = base.scene_index;
  const Scene scene = load_gltf_file(scene_path, lo);
  ArenaPool pool;
  std::vector<RenderTiming> out(types.size());
  std::vector<std::vector<double>> ratios(types.size());
  for (size_t i = 0; i < types.size(); ++i) out[i].type = types[i];
  // Rounds run [independent, the others...] and one closing independent
  // render. Each sampler's ratio in round r is taken against the independent
  // time interpolated between round r's and round r+1's at that render's
  // position, so a load that drifts during a round biases no sampler.
  RenderConfig cfg = base;
  const auto render = [&](SamplerType type) {
    cfg.sampler = type;
    return render_scene(pool, scene, cfg).stats.render_seconds;
  };
  std::vector<double> reference{render(SamplerType::Independent)};
  std::vector<std::vector<double>> round_seconds;
  for (int r = 0; r < rounds; ++r) {
    std::vector<double> seconds;
    for (SamplerType type : types) seconds.push_back(type == SamplerType::Independent ? 0.0 : render(type));
    round_seconds.push_back(std::move(seconds));
    reference.push_back(render(SamplerType::Independent));
  }
  for (int r = 0; r < rounds; ++r) {
    int position = 0;
    const int n_others = int(std::count_if(types.begin(), types.end(), [](SamplerType t) { return t != SamplerType::Independent; }));
    for (size_t i = 0; i < types.size(); ++i) {
      double seconds, ref;
      if (types[i] == SamplerType::Independent) {
        seconds = reference[size_t(r)];
        ref = seconds;
      } else {
        ++position;
        const double w = double(position) / double(n_others + 1);
        ref = (1.0 - w) * reference[size_t(r)] + w * reference[size_t(r) + 1];
        seconds = round_seconds[size_t(r)][i];
      }
      out[i].seconds.push_back(seconds);
      ratios[i].push_back(seconds / ref);
    }
  }
  for (size_t i = 0; i < types.size(); ++i) {
    out[i].median_seconds = median(out[i].seconds);
    out[i].ratio_vs_independent = median(ratios[i]);
  }
  return out;
}

}  // namespace tessera::bench
