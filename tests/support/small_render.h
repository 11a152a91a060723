#pragma once
/// A small square render of a test scene, on 2 threads.
#include "scheduler/render_scene.h"

#include <string>

namespace tessera::test {

/// `scene` at size × size pixels, spp × spp strata, max_depth `depth`, on the
/// variant and accel layout named (the config defaults unless given).
inline RenderResult render_square(const Scene& scene, int size, int depth = 0, int spp = 1,
                                  const std::string& variant = "auto", AccelType accel = kDefaultAccel) {
  RenderConfig cfg;
  cfg.accel = accel;
  cfg.width = cfg.height = size;
  cfg.spp = {spp, spp};
  cfg.max_depth = depth;
  cfg.threads = 2;
  cfg.variant = variant;
  ArenaPool pool;
  return render_scene(pool, scene, cfg);
}

}  // namespace tessera::test
