// libFuzzer target: glTF JSON or GLB bytes through the sandboxed in-memory
// loader and the conversion to a Scene. Bad input must end in an
// InputError; anything else (a crash, a sanitizer report, another
// exception, a hang or a memory blow-up past -rss_limit_mb) is a finding.
#include "io/gltf_loader.h"

#include <cstddef>
#include <cstdint>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tessera::LoadOptions opt;
  // Room for real models, small enough that one input cannot take the
  // fuzzer's memory: a limit hit must be an InputError too.
  opt.max_file_bytes = 16u << 20;
  opt.max_texture_dimension = 2048;
  opt.max_texture_pixels = 1u << 20;
  opt.max_texture_bytes = 64u << 20;
  try {
    const tessera::Scene scene = tessera::load_gltf_memory(std::span(data, size), "fuzz.gltf", opt);
    (void)scene;
  } catch (const tessera::InputError&) {
  }
  return 0;
}
