#pragma once
/// Image error measures: the error a render estimates from its own per-pixel
/// sample variance, and the true error against a reference image.
/// relMSE = mean over pixels and channels of err² / (value² + ε): the ε keeps
/// black pixels from dominating; 1e-2 is the customary choice (pbrt-v4's
/// imgtool, Rousselle et al.), stated in every stats document.
#include "core/image.h"
#include "render/film.h"

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>

namespace tessera {

inline constexpr double kRelMseEpsilon = 1e-2;

/// Mean over pixels and channels of Var(mean) / (mean² + ε), where Var(mean)
/// is each pixel's sample variance over its sample count. It treats samples
/// as independent, so for a low-discrepancy sampler it is an upper-bias
/// estimate (see README). Empty when some pixel has fewer than 2 samples:
/// a variance needs two.
[[nodiscard]] std::optional<double> estimated_relmse(const Film& film, double eps = kRelMseEpsilon);

/// One pixel's share of that estimate as a relative standard error:
/// sqrt(mean over channels of Var(mean) / (mean² + ε)). Adaptive sampling
/// stops a pixel on it: relative, so a dark pixel and a bright one stop at
/// the same visible noise, and the ε keeps a near-black pixel from sampling
/// forever; a film whose pixels all stopped at t estimates relMSE ≤ t².
/// Infinite below 2 samples.
[[nodiscard]] inline double pixel_relative_error(const FilmPixel& p, double eps = kRelMseEpsilon) {
  if (p.n < 2) return std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double m = p.mean(c);
    sum += p.variance_of_mean(c) / (m * m + eps);
  }
  return std::sqrt(sum / 3.0);
}

struct ReferenceError {
  double mse = 0.0;     ///< mean over pixels and channels of (value − ref)²
  double relmse = 0.0;  ///< mean of (value − ref)² / (ref² + ε)
};

/// Throws InputError naming `reference_name` when the sizes differ.
void check_same_size(const Film& film, const RgbImage& reference, const std::string& reference_name);

/// True error of the film's means (as float, what the EXR holds) against a
/// reference of the same size.
[[nodiscard]] ReferenceError reference_error(const Film& film, const RgbImage& reference,
                                             double eps = kRelMseEpsilon);
[[nodiscard]] ReferenceError reference_error(const RgbImage& image, const RgbImage& reference,
                                             double eps = kRelMseEpsilon);

/// Bitwise comparison of two films (every sum, sum of squares and count),
/// for determinism checks: "identical" means the same bits, not "close".
struct FilmDiff {
  bool identical = true;
  size_t differing_pixels = 0;
  int first_x = -1, first_y = -1;  ///< first differing pixel in row-major order
  double max_abs_mean_diff = 0.0;  ///< largest |mean_a − mean_b| over channels
  std::string reason;              ///< empty when identical
};
[[nodiscard]] FilmDiff compare_films(const Film& a, const Film& b);

}  // namespace tessera
