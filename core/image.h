#pragma once
/// A linear RGB float image, the renderer's output and what references,
/// error metrics and encoders (EXR, PNG) exchange.
#include <vector>

namespace tessera {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<float> rgb;  ///< interleaved, row-major from the top
};

}  // namespace tessera
