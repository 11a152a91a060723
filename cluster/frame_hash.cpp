#include "cluster/frame_hash.h"

#include <mpi.h>

#include <cinttypes>
#include <cstdio>
#include <string_view>
#include <vector>

#ifndef TESSERA_BUILD_ID
#define TESSERA_BUILD_ID "unknown"
#endif

namespace tessera::cluster {
namespace {

uint64_t fnv1a(uint64_t h, std::string_view bytes) {
  for (const char c : bytes) {
    h ^= uint64_t(uint8_t(c));
    h *= 0x100000001b3ULL;
  }
  return h;
}

/// A vector's length, then its elements' bytes (plain glm and integer types: no padding).
template <typename T>
uint64_t fnv1a(uint64_t h, const std::vector<T>& v) {
  h = fnv1a(h, std::to_string(v.size()));
  return fnv1a(h, std::string_view(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T)));
}

/// What the loader made of the files the scene names: every mesh's
/// attributes, every instance's mesh and placement, every texture's pixels.
uint64_t scene_content_hash(uint64_t h, const Scene& scene) {
  for (const Mesh& m : scene.meshes) {
    h = fnv1a(h, m.positions);
    h = fnv1a(h, m.triangles);
    h = fnv1a(h, m.triangle_material);
    h = fnv1a(h, m.normals);
    h = fnv1a(h, m.tangents);
    h = fnv1a(h, m.uv[0]);
    h = fnv1a(h, m.uv[1]);
    h = fnv1a(h, m.colors);
  }
  for (const Instance& i : scene.instances) {
    h = fnv1a(h, std::to_string(i.mesh));
    h = fnv1a(h, std::string_view(reinterpret_cast<const char*>(&i.to_world), sizeof i.to_world));
  }
  for (const TextureImage& t : scene.textures) {
    h = fnv1a(h, std::to_string(t.width) + "x" + std::to_string(t.height));
    h = fnv1a(h, t.rgba);
  }
  return h;
}

/// The scene's content, then `environment(h)`, then the parts given whole.
template <typename HashEnvironment>
uint64_t frame_hash_with(const std::string& scene_bytes, const Scene& scene, HashEnvironment environment,
                         const std::string& config_json) {
  uint64_t h = 0xcbf29ce484222325ULL;
  h = scene_content_hash(h, scene);
  h = environment(h);
  // Lengths between the parts, so that bytes moved from one to the next still differ.
  for (const std::string_view part : {std::string_view(scene_bytes), std::string_view(config_json),
                                      std::string_view(TESSERA_BUILD_ID " " __DATE__ " " __TIME__)}) {
    h = fnv1a(h, std::to_string(part.size()));
    h = fnv1a(h, part);
  }
  return h;
}

}  // namespace

uint64_t frame_hash(const std::string& scene_bytes, const Scene& scene, const RgbImage* environment_map,
                    const std::string& config_json) {
  return frame_hash_with(scene_bytes, scene, [&](uint64_t h) {
    if (!environment_map) return h;
    h = fnv1a(h, std::to_string(environment_map->width) + "x" + std::to_string(environment_map->height));
    return fnv1a(h, environment_map->rgb);
  }, config_json);
}

uint64_t frame_hash(const std::string& scene_bytes, const Scene& scene, const EnvironmentLight* environment,
                    const std::string& config_json) {
  return frame_hash_with(scene_bytes, scene, [&](uint64_t h) {
    if (!environment || environment->is_uniform()) return h;
    h = fnv1a(h, std::to_string(environment->width()) + "x" + std::to_string(environment->height()));
    std::vector<float> row(size_t(environment->width()) * 3);
    for (int j = 0; j < environment->height(); ++j) {
      for (int i = 0; i < environment->width(); ++i) {
        const vec3 t = environment->texel(i, j);
        for (int c = 0; c < 3; ++c) row[size_t(i) * 3 + size_t(c)] = t[c];
      }
      h = fnv1a(h, std::string_view(reinterpret_cast<const char*>(row.data()), row.size() * sizeof(float)));
    }
    return h;
  }, config_json);
}

int first_mismatching_rank(const MpiRuntime& mpi, uint64_t hash) {
  std::vector<uint64_t> all(mpi.root() ? size_t(mpi.size()) : 0);
  MPI_Gather(&hash, 1, MPI_UINT64_T, all.data(), 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  int bad = -1;
  if (mpi.root()) {
    for (int r = 1; r < mpi.size() && bad < 0; ++r)
      if (all[size_t(r)] != all[0]) bad = r;
    if (bad >= 0)
      std::fprintf(stderr,
                   "tessera: --mpi: rank %d's scene, config or build differs from rank 0's (frame hash %016" PRIx64
                   " against %016" PRIx64 "); every rank must run the same build on the same scene and options\n",
                   bad, all[size_t(bad)], all[0]);
  }
  MPI_Bcast(&bad, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return bad;
}

}  // namespace tessera::cluster
