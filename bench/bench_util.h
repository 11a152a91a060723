#pragma once
/// Small pieces shared by the benchmarks: the CPU's name, medians, a
/// single-thread floating-point mode equal to the renderer's.
#include <string>
#include <vector>

namespace tessera::bench {

/// A benchmark executable's main: run(argc, argv), an exception printed as
/// one line "NAME: what" with exit status 2.
int run_main(const char* name, int argc, char** argv, int (*run)(int, char**));

/// "model name" from /proc/cpuinfo, or "unknown".
[[nodiscard]] std::string cpu_model();

[[nodiscard]] double median(std::vector<double> v);

/// CPU seconds of the calling thread. On a shared machine a descheduled
/// thread's wall clock runs on while its CPU clock stops, so single-thread
/// benchmarks time with this one.
[[nodiscard]] double thread_cpu_seconds();
/// CPU seconds of the whole process (all threads).
[[nodiscard]] double process_cpu_seconds();

/// Flush-to-zero and denormals-are-zero while alive, as render_tile sets
/// them, so timed loops see the renderer's floating-point mode.
class RendererFpMode {
 public:
  RendererFpMode();
  ~RendererFpMode();
  RendererFpMode(const RendererFpMode&) = delete;
  RendererFpMode& operator=(const RendererFpMode&) = delete;

 private:
  unsigned saved_ = 0;
};

}  // namespace tessera::bench
