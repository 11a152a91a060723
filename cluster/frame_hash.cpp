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

}  // namespace

uint64_t frame_hash(const std::string& scene_bytes, const std::string& config_json) {
  uint64_t h = 0xcbf29ce484222325ULL;
  // Lengths between the parts, so that bytes moved from one to the next still differ.
  for (const std::string_view part : {std::string_view(scene_bytes), std::string_view(config_json),
                                      std::string_view(TESSERA_BUILD_ID " " __DATE__ " " __TIME__)}) {
    h = fnv1a(h, std::to_string(part.size()));
    h = fnv1a(h, part);
  }
  return h;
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
                   "tessera: --mpi: rank %d's scene file, config or build differs from rank 0's (frame hash %016" PRIx64
                   " against %016" PRIx64 "); every rank must run the same build on the same scene and options\n",
                   bad, all[size_t(bad)], all[0]);
  }
  MPI_Bcast(&bad, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return bad;
}

}  // namespace tessera::cluster
