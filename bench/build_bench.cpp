#include "bench/build_bench.h"

#include "accel/accel.h"
#include "bench/bench_util.h"

#include <tbb/task_arena.h>

#include <chrono>
#include <cstdio>
#include <thread>

namespace tessera::bench {

nlohmann::json run_build_bench(const std::string& scene_path, const Scene& scene, const std::vector<AccelType>& accels,
                               TlasMode tlas, int runs) {
  using nlohmann::json;
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  tbb::task_arena one(1), all(cores);
  json list = json::array();
  for (AccelType a : accels) {
    std::vector<double> one_wall, one_cpu, all_wall;
    AccelInfo info;
    for (int run = 0; run < runs; ++run) {
      one.execute([&] {
        const double c0 = thread_cpu_seconds();
        const auto t0 = std::chrono::steady_clock::now();
        const Accel accel(scene, tlas, a);
        one_wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        one_cpu.push_back(thread_cpu_seconds() - c0);
        info = accel.info();
      });
      all.execute([&] {
        const auto t0 = std::chrono::steady_clock::now();
        const Accel accel(scene, tlas, a);
        all_wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      });
    }
    list.push_back({{"accel", accel_type_name(a)},
                    {"one_thread_ms", median(one_wall) * 1e3},
                    {"one_thread_cpu_ms", median(one_cpu) * 1e3},
                    {"all_threads_ms", median(all_wall) * 1e3},
                    {"threads", cores},
                    {"nodes", info.bvh_nodes},
                    {"blas_leaves", info.bvh_leaves},
                    {"triangles", info.triangles},
                    {"blas_bytes", info.blas_memory_bytes},
                    {"bytes_per_triangle", info.bytes_per_triangle()},
                    {"tlas", info.tlas_used ? "on" : "off"}});
  }
  return {{"scene", scene_path}, {"cpu", cpu_model()}, {"runs", runs}, {"builds", list}};
}

std::string build_table(const nlohmann::json& j) {
  std::string s;
  char buf[300];
  std::snprintf(buf, sizeof buf, "%s: accel build, median of %d, %s\n", j["scene"].get<std::string>().c_str(),
                j["runs"].get<int>(), j["cpu"].get<std::string>().c_str());
  s += buf;
  std::snprintf(buf, sizeof buf, "%-6s %12s %12s %14s %9s %9s %8s\n", "accel", "1 thread ms", "1 thr CPU ms",
                "all threads ms", "nodes", "leaves", "B/tri");
  s += buf;
  for (const auto& b : j["builds"]) {
    std::snprintf(buf, sizeof buf, "%-6s %12.2f %12.2f %14.2f %9zu %9zu %8.1f\n", b["accel"].get<std::string>().c_str(),
                  b["one_thread_ms"].get<double>(), b["one_thread_cpu_ms"].get<double>(),
                  b["all_threads_ms"].get<double>(), b["nodes"].get<size_t>(), b["blas_leaves"].get<size_t>(),
                  b["bytes_per_triangle"].get<double>());
    s += buf;
  }
  return s;
}

}  // namespace tessera::bench
