#pragma once
/// Piecewise-constant distributions on [0,1) and [0,1)² (pbrt-v4's
/// PiecewiseConstant1D/2D): a marginal over rows and one conditional per row,
/// in flat arrays so a large map costs three allocations, not one per row.
#include "core/math.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tessera {

namespace detail {

/// Largest o in [0, n) with cdf[o] <= u, for cdf[0] = 0 <= u < cdf[n] = 1.
/// Empty cells (cdf[o] == cdf[o + 1]) are never chosen.
[[nodiscard]] inline size_t find_interval(const float* cdf, size_t n, float u) {
  size_t lo = 0, hi = n;
  while (hi - lo > 1) {
    const size_t mid = lo + (hi - lo) / 2;
    if (cdf[mid] <= u) lo = mid;
    else hi = mid;
  }
  return lo;
}

/// Fills cdf[0..n] from f[0..n) and returns the sum; an all-zero f gets the
/// uniform cdf, so a sample is still defined (its pdf, from f, is 0).
inline double build_cdf(const float* f, size_t n, float* cdf) {
  double sum = 0.0;
  for (size_t i = 0; i < n; ++i) sum += double(f[i]);
  cdf[0] = 0.0f;
  double acc = 0.0;
  for (size_t i = 0; i < n; ++i) {
    acc += sum > 0.0 ? double(f[i]) : 1.0;
    cdf[i + 1] = float(acc / (sum > 0.0 ? sum : double(n)));
  }
  cdf[n] = 1.0f;
  return sum;
}

/// x in [0,1) within cell o, continuous in u.
[[nodiscard]] inline float sample_in_cell(const float* cdf, size_t n, size_t o, float u) {
  const float width = cdf[o + 1] - cdf[o];
  const float du = width > 0.0f ? (u - cdf[o]) / width : 0.5f;
  return std::min((float(o) + glm::clamp(du, 0.0f, 1.0f)) / float(n), kOneMinusEpsilon);
}

}  // namespace detail

struct Distribution2DSample {
  vec2 uv;          ///< in [0,1)²
  float pdf;        ///< density with respect to area on [0,1)²
  uint32_t col, row;  ///< the cell sampled
};

/// f(col, row) over a `width` × `height` grid of equal cells covering [0,1)²,
/// row-major (row = the second coordinate). f must be finite and >= 0. If f is
/// zero everywhere, samples are uniform and every pdf is 0.
class Distribution2D {
 public:
  Distribution2D() = default;
  Distribution2D(std::vector<float> f, uint32_t width, uint32_t height)
      : func_(std::move(f)), width_(width), height_(height) {
    const size_t w = width_, h = height_;
    cond_cdf_.resize(h * (w + 1));
    std::vector<float> row_sums(h);
    for (size_t j = 0; j < h; ++j)
      row_sums[j] = float(detail::build_cdf(&func_[j * w], w, &cond_cdf_[j * (w + 1)]));
    marginal_cdf_.resize(h + 1);
    const double total = detail::build_cdf(row_sums.data(), h, marginal_cdf_.data());
    mean_ = float(total / (double(w) * double(h)));
    inv_mean_ = mean_ > 0.0f ? 1.0f / mean_ : 0.0f;
  }

  [[nodiscard]] uint32_t width() const { return width_; }
  [[nodiscard]] uint32_t height() const { return height_; }
  [[nodiscard]] bool empty() const { return func_.empty(); }
  /// Memory held by the tables.
  [[nodiscard]] size_t bytes() const {
    return (func_.size() + cond_cdf_.size() + marginal_cdf_.size()) * sizeof(float);
  }
  /// ∫ f over [0,1)², i.e. the mean of the cell values.
  [[nodiscard]] float integral() const { return mean_; }
  [[nodiscard]] float value(uint32_t col, uint32_t row) const { return func_[size_t(row) * width_ + col]; }

  [[nodiscard]] Distribution2DSample sample(vec2 u) const {
    const size_t w = width_, h = height_;
    const size_t row = detail::find_interval(marginal_cdf_.data(), h, u.y);
    const float v = detail::sample_in_cell(marginal_cdf_.data(), h, row, u.y);
    const float* cdf = &cond_cdf_[row * (w + 1)];
    const size_t col = detail::find_interval(cdf, w, u.x);
    const float uu = detail::sample_in_cell(cdf, w, col, u.x);
    return {vec2(uu, v), func_[row * w + col] * inv_mean_, uint32_t(col), uint32_t(row)};
  }

  /// Density at uv (area measure on [0,1)²), as sample() returns it.
  [[nodiscard]] float pdf(vec2 uv) const {
    const uint32_t col = std::min(uint32_t(std::max(uv.x, 0.0f) * float(width_)), width_ - 1);
    const uint32_t row = std::min(uint32_t(std::max(uv.y, 0.0f) * float(height_)), height_ - 1);
    return value(col, row) * inv_mean_;
  }

 private:
  std::vector<float> func_;          ///< width × height
  std::vector<float> cond_cdf_;      ///< height rows of width + 1
  std::vector<float> marginal_cdf_;  ///< over rows, height + 1
  uint32_t width_ = 0, height_ = 0;
  float mean_ = 0.0f, inv_mean_ = 0.0f;
};

}  // namespace tessera
