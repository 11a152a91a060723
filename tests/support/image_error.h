#pragma once
/// The true error of an image against a reference, computed here from the
/// definition (docs/error-and-scaling.md): over pixels and RGB channels, the
/// mean of (value − ref)² and of (value − ref)² / (ref² + ε), ε = 0.01.
#include "core/image.h"

#include <gtest/gtest.h>

namespace tessera::test {

struct TrueError {
  double mse = 0.0, relmse = 0.0;
};

inline TrueError true_error(const RgbImage& img, const RgbImage& ref, double eps = 0.01) {
  EXPECT_EQ(img.rgb.size(), ref.rgb.size());
  TrueError e;
  const size_t n = std::min(img.rgb.size(), ref.rgb.size());
  for (size_t i = 0; i < n; ++i) {
    const double d = double(img.rgb[i]) - double(ref.rgb[i]);
    e.mse += d * d;
    e.relmse += d * d / (double(ref.rgb[i]) * double(ref.rgb[i]) + eps);
  }
  if (n) {
    e.mse /= double(n);
    e.relmse /= double(n);
  }
  return e;
}

}  // namespace tessera::test
