#include "cluster/tile_state.h"

#include <cstring>
#include <stdexcept>

namespace tessera::cluster {
namespace {

size_t bytes_per_pixel(const Film& film, bool with_counts) {
  return sizeof(FilmPixel) + sizeof(uint32_t) + (with_counts ? sizeof(uint32_t) : 0) +
         (film.aovs() ? aov_slot::kCount * sizeof(double) : 0);
}

void put(std::byte*& p, const void* v, size_t n) {
  std::memcpy(p, v, n);
  p += n;
}

void get(const std::byte*& p, void* v, size_t n) {
  std::memcpy(v, p, n);
  p += n;
}

}  // namespace

void pack_pixels(Film& film, const Tile& tile, const uint32_t* counts, std::vector<std::byte>& out) {
  const size_t pixels = size_t(tile.x1 - tile.x0) * size_t(tile.y1 - tile.y0);
  const size_t start = out.size();
  out.resize(start + pixels * bytes_per_pixel(film, counts != nullptr));
  std::byte* p = out.data() + start;
  for (int y = tile.y0; y < tile.y1; ++y)
    for (int x = tile.x0; x < tile.x1; ++x) {
      put(p, &film.at(x, y), sizeof(FilmPixel));
      put(p, &film.taken_at(x, y), sizeof(uint32_t));
      if (counts) put(p, &counts[size_t(y) * size_t(film.width()) + size_t(x)], sizeof(uint32_t));
      if (const double* aov = film.aov_at(x, y)) put(p, aov, aov_slot::kCount * sizeof(double));
    }
}

size_t unpack_pixels(Film& film, const Tile& tile, uint32_t* counts, const std::byte* in, size_t size) {
  if (tile.x0 < 0 || tile.y0 < 0 || tile.x1 > film.width() || tile.y1 > film.height() || tile.x0 >= tile.x1 ||
      tile.y0 >= tile.y1)
    throw std::runtime_error("MPI tile outside the image");
  const size_t pixels = size_t(tile.x1 - tile.x0) * size_t(tile.y1 - tile.y0);
  const size_t need = pixels * bytes_per_pixel(film, counts != nullptr);
  if (size != need)
    throw std::runtime_error("MPI tile state of " + std::to_string(size) + " bytes, expected " + std::to_string(need));
  const std::byte* p = in;
  for (int y = tile.y0; y < tile.y1; ++y)
    for (int x = tile.x0; x < tile.x1; ++x) {
      get(p, &film.at(x, y), sizeof(FilmPixel));
      get(p, &film.taken_at(x, y), sizeof(uint32_t));
      if (counts) get(p, &counts[size_t(y) * size_t(film.width()) + size_t(x)], sizeof(uint32_t));
      if (double* aov = film.aov_at(x, y)) get(p, aov, aov_slot::kCount * sizeof(double));
    }
  return need;
}

}  // namespace tessera::cluster
