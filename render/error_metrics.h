#pragma once
/// Image error measures: the error a render estimates from its own per-pixel
/// sample variance, and the true error against a reference image.
/// relMSE = mean over pixels and channels of err² / (value² + ε): the ε keeps
/// black pixels from dominating; 1e-2 is the customary choice (pbrt-v4's
/// imgtool, Rousselle et al.), stated in every stats document.
#include "core/image.h"
#include "render/film.h"

#include <cstddef>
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
