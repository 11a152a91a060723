#include "render/film.h"

namespace tessera {

std::vector<float> Film::rgb() const {
  std::vector<float> out(pixels_.size() * 3);
  for (size_t i = 0; i < pixels_.size(); ++i)
    for (int c = 0; c < 3; ++c) out[3 * i + c] = float(pixels_[i].mean(c));
  return out;
}

dvec3 Film::mean_rgb() const {
  dvec3 s(0.0);
  for (const FilmPixel& p : pixels_) s += dvec3(p.mean(0), p.mean(1), p.mean(2));
  return pixels_.empty() ? s : s / double(pixels_.size());
}

}  // namespace tessera
