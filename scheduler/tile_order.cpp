#include "scheduler/tile_order.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace tessera {
namespace {

uint64_t morton2(uint32_t x, uint32_t y) {
  auto spread = [](uint64_t v) {
    v &= 0xffffffffull;
    v = (v | (v << 16)) & 0x0000ffff0000ffffull;
    v = (v | (v << 8)) & 0x00ff00ff00ff00ffull;
    v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0full;
    v = (v | (v << 2)) & 0x3333333333333333ull;
    v = (v | (v << 1)) & 0x5555555555555555ull;
    return v;
  };
  return spread(x) | (spread(y) << 1);
}

}  // namespace

std::vector<Tile> make_tiles(int width, int height, int tile_size, TileOrder order) {
  const int nx = (width + tile_size - 1) / tile_size;
  const int ny = (height + tile_size - 1) / tile_size;
  struct Keyed {
    double key;
    int tx, ty;
  };
  std::vector<Keyed> keyed;
  keyed.reserve(size_t(nx) * size_t(ny));
  const double cx = 0.5 * (nx - 1), cy = 0.5 * (ny - 1);
  for (int ty = 0; ty < ny; ++ty) {
    for (int tx = 0; tx < nx; ++tx) {
      double key = 0.0;
      switch (order) {
        case TileOrder::RowMajor: key = double(ty) * nx + tx; break;
        case TileOrder::Morton: key = double(morton2(uint32_t(tx), uint32_t(ty))); break;
        case TileOrder::Spiral: {
          // Rings of Chebyshev distance from the centre, each ring by angle.
          const double dx = tx - cx, dy = ty - cy;
          const double ring = std::max(std::abs(dx), std::abs(dy));
          const double angle = std::atan2(dy, dx) + M_PI;  // [0, 2π]
          key = std::floor(ring) * 8.0 + angle;
          break;
        }
      }
      keyed.push_back({key, tx, ty});
    }
  }
  std::stable_sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) { return a.key < b.key; });
  std::vector<Tile> tiles;
  tiles.reserve(keyed.size());
  for (const Keyed& k : keyed) {
    const int x0 = k.tx * tile_size, y0 = k.ty * tile_size;
    tiles.push_back({x0, y0, std::min(width, x0 + tile_size), std::min(height, y0 + tile_size)});
  }
  return tiles;
}

}  // namespace tessera
