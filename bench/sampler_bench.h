#pragma once
/// Sampler benchmarks (`tessera bench sampler`): the cost of one sample
/// dimension for every sampler, and the render time of a scene per sampler
/// as a ratio to the independent sampler. Both interleave the samplers round
/// by round (A B C A B C ...) and report medians, so a machine that other
/// work loads unevenly over time biases no sampler against another.
#include "render/render_config.h"
#include "sampling/sampler_type.h"

#include <cstdint>
#include <string>
#include <vector>

namespace tessera::bench {

struct SamplerTimingOptions {
  int rounds = 7;              ///< interleaved repetitions; the median is reported
  int dims = 32;               ///< dimensions drawn per pixel sample (after the film offset)
  int samples_per_pixel = 16;  ///< sample indices 0..spp-1 of every pixel
  int tile = 64;               ///< pixels: a tile x tile block of a 500 x 500 film
  uint64_t seed = 0;
  /// Also time pbrt-v4's exact Owen loop (lab/halton_owen_pbrt.h's
  /// HaltonOwenPbrtSampler, not a config choice), listed as
  /// "halton-owen-pbrt", for comparison.
  bool include_pbrt_owen = true;
};

struct SamplerTiming {
  std::string name;  ///< sampler_type_name(), or "halton-owen-pbrt"
  double ns_per_dim_path = 0;  ///< integrator pattern: pixel2d, then (2D, 1D, 2D) per bounce
  double ns_per_dim_1d = 0;    ///< get1d() only
  double ns_per_start = 0;     ///< start_pixel_sample() + get_pixel2d()
  std::vector<double> path_runs;  ///< every round's ns/dim (path pattern), for the spread
};

/// Times every sampler type in `types` (in one process, interleaved), plus
/// the pbrt-exact Owen reference if opt.include_pbrt_owen.
[[nodiscard]] std::vector<SamplerTiming> time_samplers(const std::vector<SamplerType>& types,
                                                       const SamplerTimingOptions& opt);

struct RenderTiming {
  SamplerType type{};
  double median_seconds = 0;            ///< render_seconds (wall clock of the tile loop)
  double median_cpu_seconds = 0;        ///< process CPU time of the render (includes the accel build)
  double ratio_vs_independent = 0;      ///< median of the per-round wall-clock ratios
  double cpu_ratio_vs_independent = 0;  ///< median of the per-round CPU-time ratios
  std::vector<double> seconds;          ///< render_seconds of every round
  std::vector<double> cpu_seconds;      ///< CPU seconds of every round
};

/// Renders `scene_path` with `base` once per sampler per round, interleaved
/// with independent renders, and returns wall and CPU seconds per sampler
/// with their ratios to independent (medians over rounds). On a machine
/// that other work loads, CPU time is the steadier of the two.
[[nodiscard]] std::vector<RenderTiming> time_renders(const std::string& scene_path, const RenderConfig& base,
                                                     const std::vector<SamplerType>& types, int rounds);

}  // namespace tessera::bench
