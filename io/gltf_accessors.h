#pragma once
/// Reading glTF accessors into plain arrays: every index and byte range is
/// checked before it is touched (hostile counts and offsets must not overflow
/// into a small size), byte strides are honoured, normalised integer
/// components become floats as the glTF spec says, and sparse accessors are
/// applied on top of their base (or of zeros when they have no bufferView).
/// Errors throw InputError naming the file and the accessor.
#include "core/input_error.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace tessera::gltf {

class AccessorReader {
 public:
  AccessorReader(const tinygltf::Model& m, std::string name) : m_(m), name_(std::move(name)) {}

  /// Accessor `ai` as `ncomp` floats per element (the accessor's type must
  /// have exactly `ncomp` components, or `ncomp_alt` when that is non-zero).
  /// Returns the components per element actually read through `out_ncomp`.
  [[nodiscard]] std::vector<float> floats(int ai, const std::string& field, int ncomp, int ncomp_alt = 0,
                                          int* out_ncomp = nullptr) const;
  /// An index accessor (unsigned byte, short or int scalars).
  [[nodiscard]] std::vector<uint32_t> indices(int ai, const std::string& field) const;
  /// The element count of accessor `ai` (validated index).
  [[nodiscard]] size_t count(int ai, const std::string& field) const;
  /// Checks that accessor `ai`'s declared elements lie where it says (inside
  /// its bufferView, or within kMaxImplicitCount without one) without reading
  /// them, so its size can be charged before it is read.
  void check_range(int ai, const std::string& field) const;
  /// The component type of accessor `ai` (5126 = float).
  [[nodiscard]] int component_type(int ai, const std::string& field) const;

  /// Largest element count accepted for an accessor with no bufferView (all zeros
  /// plus sparse values): bounds the memory a tiny hostile file can request.
  static constexpr size_t kMaxImplicitCount = size_t(1) << 26;

 private:
  struct Range {
    const uint8_t* data;
    size_t stride;
  };
  [[noreturn]] void fail(const std::string& field, const std::string& msg) const;
  /// Validates that `count` elements of `elem` bytes at `offset` with `stride`
  /// fit in buffer view `bv`; returns a pointer to the first one.
  Range view_range(int bv, size_t offset, size_t count, size_t elem, bool allow_stride, const std::string& field) const;

  /// Validates accessor `ai`'s sparse block and calls put(target index, value bytes) per substitution.
  void for_each_sparse(int ai, size_t elem, const std::function<void(uint32_t, const uint8_t*)>& put) const;

  const tinygltf::Model& m_;
  std::string name_;
};

}  // namespace tessera::gltf
