#pragma once
/// A rectangle of pixels, the unit of scheduling.
namespace tessera {

struct Tile {
  int x0, y0, x1, y1;  ///< half-open: [x0, x1) × [y0, y1)
};

}  // namespace tessera
