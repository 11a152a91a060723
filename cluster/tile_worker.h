#pragma once
/// A rank other than 0: renders the tiles rank 0 sends, one at a time, on
/// its own `threads` threads (the tile's rows in parallel: pixels are
/// independent), on top of the pixel state that came with each, and sends
/// the whole state back, until rank 0 says the frame is done.
#include "scheduler/render_session.h"

namespace tessera::cluster {

void serve_tiles(ArenaPool& pool, RenderSession& session);

}  // namespace tessera::cluster
