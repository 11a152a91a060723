#pragma once
/// The benchmark scenes: each one's setup (size, samples, depth) and, where
/// the materials allow one, its Mitsuba 3 twin and how the peer script
/// renders it. The one list that `tessera_peer_bench --scenes` and
/// `tessera bench render|limit --scenes` read.
#include "render/render_config.h"

#include <string>
#include <string_view>
#include <vector>

namespace tessera::bench {

struct BenchScene {
  std::string name;
  std::string gltf;  ///< relative to the source tree
  int width = 500, height = 500;
  int spp_x = 3, spp_y = 3;
  int max_depth = 10;
  /// The twin: a script (relative to the source tree), its scene folder, and
  /// its arguments beyond --spp, --depth and --threads (the size among them).
  /// Empty script: no twin.
  std::string mitsuba_script, mitsuba_scene;
  std::vector<std::string> mitsuba_args;
  std::string reference;  ///< the setup's reference image (relative), "" none
  std::string what;
};

[[nodiscard]] const std::vector<BenchScene>& bench_scenes();
/// The named scene; std::invalid_argument listing the names otherwise.
[[nodiscard]] const BenchScene& bench_scene(std::string_view name);
/// Names separated by commas, each checked.
[[nodiscard]] std::vector<const BenchScene*> bench_scene_list(const std::string& names);
/// "cornell-bunny, open-bunny, ..." for help texts.
[[nodiscard]] std::string bench_scene_names();

/// The config defaults with the scene's size, strata and depth, 1 thread.
[[nodiscard]] RenderConfig bench_setup(const BenchScene& s);

}  // namespace tessera::bench
