#pragma once
/// The accel's vocabulary: which layout, whether a TLAS, and what the build
/// produced (for the stats).
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace tessera {

enum class TlasMode { Off, On, Auto };

/// The ray-query layout: the binary BVH, or the 4- and 8-wide SoA BVHs.
enum class AccelType { Bvh2, Bvh4, Bvh8 };

/// The fastest layout measured (bench/README.md): 8 wide where the build
/// may use AVX2 or AVX-512, else 4 wide (SSE), since 8 wide in scalar lanes
/// would be slower.
#if defined(__AVX2__)
inline constexpr AccelType kDefaultAccel = AccelType::Bvh8;
#else
inline constexpr AccelType kDefaultAccel = AccelType::Bvh4;
#endif

[[nodiscard]] constexpr std::string_view accel_type_name(AccelType a) {
  switch (a) {
    case AccelType::Bvh2: return "bvh2";
    case AccelType::Bvh4: return "bvh4";
    case AccelType::Bvh8: return "bvh8";
  }
  return "?";
}

[[nodiscard]] constexpr std::optional<AccelType> parse_accel_type(std::string_view s) {
  if (s == "bvh2") return AccelType::Bvh2;
  if (s == "bvh4") return AccelType::Bvh4;
  if (s == "bvh8") return AccelType::Bvh8;
  return std::nullopt;
}

struct AccelInfo {
  AccelType accel = kDefaultAccel;
  std::string isa;  ///< instruction set of the node test ("avx512", "avx2", "sse2", "scalar")
  bool tlas_used = false;
  std::string tlas_reason;
  double tlas_cost_list_ns = 0.0;  ///< cost-model estimates per ray (tlas "auto"); 0 when not evaluated
  double tlas_cost_tlas_ns = 0.0;
  size_t blas_count = 0;
  size_t bvh_nodes = 0;   ///< BLAS and TLAS nodes
  size_t bvh_leaves = 0;  ///< BLAS leaves
  size_t triangles = 0;   ///< triangles in the BLASes (each mesh once)
  size_t memory_bytes = 0;       ///< BLAS + TLAS: nodes, triangle data, index maps
  size_t blas_memory_bytes = 0;  ///< BLAS nodes + triangle data + index maps
  double build_seconds = 0.0;
  double blas_build_seconds = 0.0;
  double tlas_build_seconds = 0.0;

  /// BLAS bytes per triangle: nodes, triangle data and index maps.
  [[nodiscard]] double bytes_per_triangle() const {
    return triangles ? double(blas_memory_bytes) / double(triangles) : 0.0;
  }
};

}  // namespace tessera
