#pragma once
/// Cutting the image into tiles, and the order they are handed out in.
#include "render/render_config.h"
#include "render/tile.h"

#include <vector>

namespace tessera {

/// tile_size² tiles (edge tiles smaller) in the requested order:
/// row-major; Morton (Z-order, keeps consecutive tiles close); or a spiral
/// from the centre (the interesting part of an image first, for previews).
[[nodiscard]] std::vector<Tile> make_tiles(int width, int height, int tile_size, TileOrder order);

}  // namespace tessera
