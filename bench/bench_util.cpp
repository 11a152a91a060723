#include "bench/bench_util.h"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <exception>
#include <fstream>

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace tessera::bench {

int run_main(const char* name, int argc, char** argv, int (*run)(int, char**)) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 2;
  }
}

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

#if defined(__SSE2__)
RendererFpMode::RendererFpMode() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040); }
RendererFpMode::~RendererFpMode() { _mm_setcsr(saved_); }
#else
RendererFpMode::RendererFpMode() = default;
RendererFpMode::~RendererFpMode() = default;
#endif

}  // namespace tessera::bench
