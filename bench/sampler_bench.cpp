#include "bench/sampler_bench.h"

#include "scheduler/arena_pool.h"
#include "io/gltf_loader.h"
#include "lab/halton_owen_pbrt.h"
#include "scheduler/render_scene.h"
#include "sampling/sampler.h"

#include <algorithm>
#include <array>
#include <ctime>
#include <functional>
#include <stdexcept>

namespace tessera::bench {
namespace {

/// CPU time of the calling thread: unlike wall time it does not count the
/// time the thread waits while other processes hold the core, which on a
/// shared machine is most of the noise.
double thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e9 + double(ts.tv_nsec);
}

/// CPU time of the whole process: a 1-thread render runs on one TBB worker
/// (or the caller), so this is that thread's time plus a little bookkeeping.
double process_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e9 + double(ts.tv_nsec);
}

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
  const double t0 = thread_cpu_ns();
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
  const double ns = thread_cpu_ns() - t0;
  g_sink = g_sink + sum;
  return ns / double(units);
}

}  // namespace

std::vector<SamplerTiming> time_samplers(const std::vector<SamplerType>& types, const SamplerTimingOptions& opt) {
  if (opt.rounds < 1 || opt.dims < 1 || opt.samples_per_pixel < 1 || opt.tile < 1)
    throw std::invalid_argument("time_samplers: rounds, dims, spp and tile must be positive");
  // One runner per row: builds its sampler and times the three patterns.
  struct Row {
    std::string name;
    std::function<void(std::vector<double>*)> run;  // appends path, 1D, start
  };
  std::vector<Row> rows;
  const auto runner = [&opt](auto sampler) {
    return [&opt, sampler](std::vector<double>* out) {
      out[0].push_back(time_pattern(sampler, opt, Pattern::Path));
      out[1].push_back(time_pattern(sampler, opt, Pattern::OneD));
      out[2].push_back(time_pattern(sampler, opt, Pattern::Start));
    };
  };
  for (SamplerType type : types) {
    with_sampler(SamplerSetup{type, opt.seed, 500, 500},
                 [&](auto& s) { rows.push_back({std::string(sampler_type_name(type)), runner(s)}); });
    if (type == SamplerType::HaltonOwen && opt.include_pbrt_owen)
      rows.push_back({"halton-owen-pbrt", runner(HaltonOwenPbrtSampler(SamplerSetup{type, opt.seed, 500, 500}))});
  }
  std::vector<std::array<std::vector<double>, 3>> runs(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {  // untimed: builds lazy tables, warms caches
    std::array<std::vector<double>, 3> scratch;
    rows[i].run(scratch.data());
  }
  for (int r = 0; r < opt.rounds; ++r)
    for (size_t i = 0; i < rows.size(); ++i) rows[i].run(runs[i].data());
  std::vector<SamplerTiming> out(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    out[i].name = rows[i].name;
    out[i].path_runs = runs[i][0];
    out[i].ns_per_dim_path = median(runs[i][0]);
    out[i].ns_per_dim_1d = median(runs[i][1]);
    out[i].ns_per_start = median(runs[i][2]);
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
  RenderConfig cfg = base;
  struct Times {
    double wall = 0, cpu = 0;
  };
  const auto render = [&](SamplerType type) {
    cfg.sampler = type;
    const double cpu0 = process_cpu_ns();
    const double wall = render_scene(pool, scene, cfg).stats.render_seconds;
    return Times{wall, (process_cpu_ns() - cpu0) * 1e-9};
  };
  // Rounds run [the others...] between independent renders. Each sampler's
  // ratio in round r is taken against the independent time interpolated
  // between the renders before and after the round at that render's
  // position, so a load that drifts during a round biases no sampler.
  std::vector<Times> reference{render(SamplerType::Independent)};
  std::vector<std::vector<Times>> round_times;
  for (int r = 0; r < rounds; ++r) {
    std::vector<Times> times;
    for (SamplerType type : types) times.push_back(type == SamplerType::Independent ? Times{} : render(type));
    round_times.push_back(std::move(times));
    reference.push_back(render(SamplerType::Independent));
  }
  const int n_others = int(std::count_if(types.begin(), types.end(), [](SamplerType t) { return t != SamplerType::Independent; }));
  std::vector<RenderTiming> out(types.size());
  std::vector<std::vector<double>> wall_ratios(types.size()), cpu_ratios(types.size());
  for (size_t i = 0; i < types.size(); ++i) out[i].type = types[i];
  for (int r = 0; r < rounds; ++r) {
    int position = 0;
    for (size_t i = 0; i < types.size(); ++i) {
      Times t = reference[size_t(r)], ref = t;
      if (types[i] != SamplerType::Independent) {
        const double w = double(++position) / double(n_others + 1);
        ref.wall = (1.0 - w) * reference[size_t(r)].wall + w * reference[size_t(r) + 1].wall;
        ref.cpu = (1.0 - w) * reference[size_t(r)].cpu + w * reference[size_t(r) + 1].cpu;
        t = round_times[size_t(r)][i];
      }
      out[i].seconds.push_back(t.wall);
      out[i].cpu_seconds.push_back(t.cpu);
      wall_ratios[i].push_back(t.wall / ref.wall);
      cpu_ratios[i].push_back(t.cpu / ref.cpu);
    }
  }
  for (size_t i = 0; i < types.size(); ++i) {
    out[i].median_seconds = median(out[i].seconds);
    out[i].median_cpu_seconds = median(out[i].cpu_seconds);
    out[i].ratio_vs_independent = median(wall_ratios[i]);
    out[i].cpu_ratio_vs_independent = median(cpu_ratios[i]);
  }
  return out;
}

}  // namespace tessera::bench
