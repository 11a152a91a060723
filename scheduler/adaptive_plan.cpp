#include "scheduler/adaptive_plan.h"

#include "render/error_metrics.h"

#include <algorithm>
#include <cmath>

namespace tessera {
namespace {

uint64_t round_up(uint64_t n, uint64_t round) { return (n + round - 1) / round * round; }

/// Each value replaced by the largest of it and its two neighbours along
/// (dx, dy) in a w × h image: one axis of a 3×3 maximum.
std::vector<double> max_with_neighbours(const std::vector<double>& in, int w, int h, int dx, int dy) {
  std::vector<double> out(in.size());
  const auto at = [&](int x, int y) { return in[size_t(y) * size_t(w) + size_t(x)]; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double m = at(x, y);
      if (x - dx >= 0 && y - dy >= 0) m = std::max(m, at(x - dx, y - dy));
      if (x + dx < w && y + dy < h) m = std::max(m, at(x + dx, y + dy));
      out[size_t(y) * size_t(w) + size_t(x)] = m;
    }
  return out;
}

/// Each pixel's error, then the largest over its 3×3 neighbourhood (a
/// separable maximum: along rows, then along columns).
std::vector<double> neighbourhood_errors(const Film& film) {
  const int w = film.width(), h = film.height();
  std::vector<double> own(size_t(w) * size_t(h));
  for (size_t i = 0; i < own.size(); ++i) own[i] = pixel_relative_error(film.pixels()[i]);
  return max_with_neighbours(max_with_neighbours(own, w, h, 1, 0), w, h, 0, 1);
}

}  // namespace

AdaptivePass plan_adaptive_pass(const Film& film, const AdaptiveSpec& spec, uint64_t round, uint64_t cap) {
  const std::vector<uint32_t>& taken = film.samples_taken();
  const uint64_t min_spp = std::min(cap, round_up(spec.min_spp, round));
  AdaptivePass pass;
  pass.counts.assign(taken.size(), 0);
  const bool all_past_min =
      std::all_of(taken.begin(), taken.end(), [&](uint32_t n) { return n >= min_spp; });
  const std::vector<double> errors = all_past_min ? neighbourhood_errors(film) : std::vector<double>{};
  for (size_t i = 0; i < taken.size(); ++i) {
    const uint64_t n = taken[i];
    uint64_t add = 0;
    if (n < min_spp) {
      add = min_spp - n;
    } else if (n < cap && !all_past_min) {
      add = 0;  // waits for the others to reach min_spp, when its error can be judged with theirs
    } else if (n < cap) {
      const double e = errors[i];
      if (e <= spec.threshold) {
        ++pass.converged;
      } else {
        const double ratio = std::isfinite(e) ? e / spec.threshold : 2.0;
        const double needed = double(n) * ratio * ratio - double(n);
        const uint64_t wanted = needed >= double(cap) ? cap : uint64_t(std::ceil(needed));
        add = std::clamp(round_up(wanted, round), round, std::max(round, round_up(n, round)));
        add = std::min(add, cap - n);
      }
    }
    pass.counts[i] = uint32_t(add);
    pass.samples += add;
    pass.active += add > 0;
  }
  return pass;
}

void shrink_pass(AdaptivePass& pass, uint64_t samples) {
  if (samples >= pass.samples) return;
  const double f = pass.samples ? double(samples) / double(pass.samples) : 0.0;
  pass.samples = 0;
  pass.active = 0;
  for (uint32_t& c : pass.counts) {
    c = uint32_t(std::floor(double(c) * f));
    pass.samples += c;
    pass.active += c > 0;
  }
}

}  // namespace tessera
