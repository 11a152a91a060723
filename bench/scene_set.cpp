#include "bench/scene_set.h"

#include <stdexcept>
#include <sstream>

namespace tessera::bench {

const std::vector<BenchScene>& bench_scenes() {
  static const std::vector<BenchScene> scenes = [] {
    std::vector<BenchScene> v;
    v.push_back({"cornell-bunny", "scenes/cornell-bunny.gltf", 500, 500, 3, 3, 10,
                 "../shared/tools/mitsuba_render.py", "scenes/refs/mitsuba-cornell-bunny", {"--size", "500"},
                 "scenes/refs/cornell-bunny-500-d10.exr",
                 "the profiling setup: a closed box of Lambertian walls"});
    // The open scenes: 320x240, 4x4 strata, depth 5, black sky.
    for (const auto& [suffix, what] :
         {std::pair<std::string, std::string>{"", "open floor, one small light, Lambertian bunny"},
          {"-metal", "open floor, one small light, GGX metal bunny (roughness 0.3)"},
          {"-glass", "open floor, one small light, glass bunny (IOR 1.5)"}})
      v.push_back({"open-bunny" + suffix, "scenes/open-bunny/open-bunny" + suffix + ".gltf", 320, 240, 4, 4, 5,
                   "tools/mitsuba_env_render.py", "scenes/open-bunny/mitsuba",
                   {"--env", "none", "--scene-json", "scene" + suffix + ".json", "--width", "320", "--height",
                    "240"},
                   suffix.empty() ? "scenes/open-bunny/refs/open-bunny-320x240-d5.exr" : "", what});
    // A real model as a user sends one: textured, no light, no camera.
    v.push_back({"milk-truck", "scenes/samples/CesiumMilkTruck/CesiumMilkTruck.glb", 320, 240, 4, 4, 5, "", "", {}, "",
                 "a real textured glTF model (Cesium Milk Truck: JPEG atlas, metal-rough and glass, 3,624 triangles) "
                 "with no light and no camera, lit by the automatic environment and framed by the automatic camera: "
                 "no twin (textured metal-rough materials)"});
    v.push_back({"bunny-field", "scenes/bunny-field.gltf", 320, 180, 2, 2, 5, "", "", {}, "",
                 "1,024 bunny instances (71 M triangles) on a floor: no Mitsuba twin (instancing)"});
    return v;
  }();
  return scenes;
}

std::string bench_scene_names() {
  std::string s;
  for (const BenchScene& b : bench_scenes()) s += (s.empty() ? "" : ", ") + b.name;
  return s;
}

const BenchScene& bench_scene(std::string_view name) {
  for (const BenchScene& b : bench_scenes())
    if (b.name == name) return b;
  throw std::invalid_argument("unknown benchmark scene '" + std::string(name) + "' (" + bench_scene_names() + ")");
}

std::vector<const BenchScene*> bench_scene_list(const std::string& names) {
  std::vector<const BenchScene*> out;
  std::stringstream ss(names);
  for (std::string n; std::getline(ss, n, ',');) out.push_back(&bench_scene(n));
  if (out.empty()) throw std::invalid_argument("no benchmark scene named (" + bench_scene_names() + ")");
  return out;
}

RenderConfig bench_setup(const BenchScene& s) {
  RenderConfig cfg;
  cfg.width = s.width;
  cfg.height = s.height;
  cfg.spp = {s.spp_x, s.spp_y};
  cfg.max_depth = s.max_depth;
  cfg.threads = 1;
  return cfg;
}

}  // namespace tessera::bench
