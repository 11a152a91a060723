/// The cost of features a scene does not use: renders one scene through the
/// render path chosen for it ("auto") and through the full-featured path,
/// alternating, in one process, and prints both times and their ratio.
///
///   variant_bench [SCENE.gltf] [--size N] [--spp N] [--reps N]
///
/// Times are process CPU seconds (robust to other processes on the machine)
/// and wall seconds of the tile loop; the best of `reps` runs of each counts.
/// Both paths must render the same image: the image means are printed too.
#include "scheduler/arena_pool.h"
#include "io/gltf_loader.h"
#include "scheduler/render_scene.h"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

namespace {

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec) + double(u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene_path = std::string(TESSERA_SOURCE_DIR) + "/scenes/cornell-bunny.gltf";
  int size = 200, spp = 2, reps = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::atoi(argv[++i]) : 0; };
    if (a == "--size") size = next();
    else if (a == "--spp") spp = next();
    else if (a == "--reps") reps = next();
    else if (a == "-h" || a == "--help") {
      std::puts("usage: variant_bench [SCENE.gltf] [--size N] [--spp N] [--reps N]");
      return 0;
    } else scene_path = a;
  }
  if (size < 1 || spp < 1 || reps < 1) {
    std::fputs("variant_bench: --size, --spp and --reps must be >= 1\n", stderr);
    return 2;
  }
  const tessera::Scene scene = tessera::load_gltf_file(scene_path);
  tessera::ArenaPool pool;
  tessera::RenderConfig cfg;
  cfg.width = cfg.height = size;
  cfg.spp = {spp, spp};
  cfg.threads = 1;

  struct Best {
    double cpu = 1e300, wall = 1e300;
    std::string path;
    tessera::dvec3 mean{0.0};
  };
  Best best[2];
  const char* modes[2] = {"auto", "full"};
  for (int r = 0; r < reps; ++r) {
    for (int m = 0; m < 2; ++m) {  // alternate, so drifting machine load hits both alike
      cfg.variant = modes[m];
      const double c0 = cpu_seconds();
      const tessera::RenderResult res = tessera::render_scene(pool, scene, cfg);
      const double cpu = cpu_seconds() - c0;
      best[m].cpu = std::min(best[m].cpu, cpu);
      best[m].wall = std::min(best[m].wall, res.stats.render_seconds);
      best[m].path = res.stats.variant;
      best[m].mean = res.film.mean_rgb();
    }
  }
  std::printf("scene %s, %dx%d, %dx%d spp, depth %d, 1 thread, best of %d\n", scene_path.c_str(), size, size, spp, spp,
              cfg.max_depth, reps);
  for (int m = 0; m < 2; ++m)
    std::printf("%-5s path %-24s cpu %.3f s  wall %.3f s  mean (%.6f, %.6f, %.6f)\n", modes[m], best[m].path.c_str(),
                best[m].cpu, best[m].wall, best[m].mean.x, best[m].mean.y, best[m].mean.z);
  std::printf("full / specialised: cpu %.3f, wall %.3f\n", best[1].cpu / best[0].cpu, best[1].wall / best[0].wall);
  return 0;
}
