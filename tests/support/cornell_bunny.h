#pragma once
/// The profiling scene (scenes/cornell-bunny.gltf), loaded once per test
/// process and shared by the tests that render it.
#include "io/gltf_loader.h"
#include "support/test_scenes.h"

namespace tessera::test {

[[nodiscard]] inline const Scene& cornell_bunny() {
  static const Scene s = load_gltf_file(source_path("scenes/cornell-bunny.gltf"));
  return s;
}

}  // namespace tessera::test
