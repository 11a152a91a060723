#include "render/error_metrics.h"

#include "core/input_error.h"

#include <cmath>
#include <cstring>

namespace tessera {

std::optional<double> estimated_relmse(const Film& film, double eps) {
  const auto& px = film.pixels();
  if (px.empty()) return std::nullopt;
  double sum = 0.0;
  for (const FilmPixel& p : px) {
    if (p.n < 2) return std::nullopt;
    for (int c = 0; c < 3; ++c) {
      const double m = p.mean(c);
      sum += p.variance_of_mean(c) / (m * m + eps);
    }
  }
  return sum / double(3 * px.size());
}

void check_same_size(const Film& film, const RgbImage& reference, const std::string& reference_name) {
  if (film.width() != reference.width || film.height() != reference.height)
    throw InputError(InputError::Kind::Invalid, reference_name,
                     "reference is " + std::to_string(reference.width) + "x" + std::to_string(reference.height) +
                         " but the render is " + std::to_string(film.width()) + "x" + std::to_string(film.height()) +
                         " (set width/height to match)");
}

namespace {

ReferenceError error_of(const float* image, const RgbImage& reference, double eps) {
  ReferenceError e;
  const size_t n = reference.rgb.size();
  if (n == 0) return e;
  for (size_t i = 0; i < n; ++i) {
    const double r = reference.rgb[i];
    const double d = double(image[i]) - r;
    e.mse += d * d;
    e.relmse += d * d / (r * r + eps);
  }
  e.mse /= double(n);
  e.relmse /= double(n);
  return e;
}

}  // namespace

ReferenceError reference_error(const Film& film, const RgbImage& reference, double eps) {
  check_same_size(film, reference, "reference");
  return error_of(film.rgb().data(), reference, eps);
}

ReferenceError reference_error(const RgbImage& image, const RgbImage& reference, double eps) {
  if (image.width != reference.width || image.height != reference.height || image.rgb.size() != reference.rgb.size())
    throw InputError(InputError::Kind::Invalid, "reference", "image and reference differ in size");
  return error_of(image.rgb.data(), reference, eps);
}

FilmDiff compare_films(const Film& a, const Film& b) {
  FilmDiff d;
  if (a.width() != b.width() || a.height() != b.height()) {
    d.identical = false;
    d.reason = "sizes differ: " + std::to_string(a.width()) + "x" + std::to_string(a.height()) + " vs " +
               std::to_string(b.width()) + "x" + std::to_string(b.height());
    return d;
  }
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      const FilmPixel& p = a.at(x, y);
      const FilmPixel& q = b.at(x, y);
      // memcmp: the same bits, so −0 vs +0 or two NaNs count as they are stored.
      const bool same = p.n == q.n && std::memcmp(p.sum, q.sum, sizeof p.sum) == 0 &&
                        std::memcmp(p.sum_sq, q.sum_sq, sizeof p.sum_sq) == 0;
      if (same) continue;
      if (d.identical) {
        d.first_x = x;
        d.first_y = y;
      }
      d.identical = false;
      ++d.differing_pixels;
      for (int c = 0; c < 3; ++c) d.max_abs_mean_diff = std::max(d.max_abs_mean_diff, std::abs(p.mean(c) - q.mean(c)));
    }
  }
  if (!d.identical)
    d.reason = std::to_string(d.differing_pixels) + " pixels differ, first at (" + std::to_string(d.first_x) + ", " +
               std::to_string(d.first_y) + "), max |mean difference| " + std::to_string(d.max_abs_mean_diff);
  return d;
}

}  // namespace tessera
