#pragma once
/// Mean HDR-FLIP (Andersson et al. 2021, NVIDIA's maintained implementation,
/// PyPI package `flip-evaluator`) of an image against a reference, through
/// tools/flip_metric.py. Optional: when Python or the package is missing the
/// value is empty and the note says why and how to install it.
#include "core/image.h"

#include <optional>
#include <string>

namespace tessera {

struct FlipResult {
  std::optional<double> value;
  std::string note;  ///< how it was computed, or why it could not be
};

[[nodiscard]] FlipResult hdr_flip(const RgbImage& image, const RgbImage& reference);

}  // namespace tessera
