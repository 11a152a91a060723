#pragma once
/// A tile's pixel state as bytes: each pixel's FilmPixel sums, its samples
/// taken and its AOV sums, whole. Workers render on top of exactly the state
/// rank 0 holds and send the whole state back, which rank 0 copies in:
/// adding a delta instead would sum in another order ((a+b)+c is not
/// a+(b+c) in floating point) and the image would no longer match a
/// one-process render bit for bit. Both ends run the same build (frame_hash.h),
/// so the structs travel as their bytes.
#include "accel/trace_counters.h"
#include "render/film.h"
#include "render/tile.h"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace tessera::cluster {

/// Before a work item's pixels.
struct WorkHeader {
  uint32_t tile = 0;  ///< index into the session's tiles
  int32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// Before a result's pixels.
struct ResultHeader {
  uint32_t tile = 0;
  double seconds = 0.0;      ///< wall time of the tile on the worker
  double cpu_seconds = 0.0;  ///< the worker's CPU time for it, all its threads
  TraceCounters counters;
};

/// Appends the state of `tile`'s pixels (row-major in the tile) to `out`;
/// with `counts` (row-major over the image), each pixel's samples to take.
void pack_pixels(Film& film, const Tile& tile, const uint32_t* counts, std::vector<std::byte>& out);
/// Reads what pack_pixels wrote at `in` into `film` (and `counts`, when
/// given); returns the bytes read. Throws std::runtime_error when `size`
/// is not what the tile needs.
size_t unpack_pixels(Film& film, const Tile& tile, uint32_t* counts, const std::byte* in, size_t size);

template <typename T>
void append_struct(std::vector<std::byte>& out, const T& v) {
  const size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &v, sizeof(T));
}
/// The struct at the start of `bytes`; std::runtime_error when too short.
template <typename T>
[[nodiscard]] T read_struct(const std::vector<std::byte>& bytes) {
  if (bytes.size() < sizeof(T)) throw std::runtime_error("MPI message shorter than its header");
  T v;
  std::memcpy(&v, bytes.data(), sizeof(T));
  return v;
}

}  // namespace tessera::cluster
