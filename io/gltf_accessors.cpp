#include "io/gltf_accessors.h"

#include <tiny_gltf.h>

#include <cmath>
#include <cstring>

namespace tessera::gltf {
namespace {

using u128 = unsigned __int128;

std::string idx(const char* array, int i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

/// One component as float: normalised integers map to [0,1] or [-1,1] (glTF
/// 3.11), plain integers keep their value (KHR_mesh_quantization's meaning).
float component(const uint8_t* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? float(*p) / 255.0f : float(*p);
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const float v = float(int8_t(*p));
      return normalized ? std::max(v / 127.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t s;
      std::memcpy(&s, p, 2);
      return normalized ? float(s) / 65535.0f : float(s);
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t s;
      std::memcpy(&s, p, 2);
      return normalized ? std::max(float(s) / 32767.0f, -1.0f) : float(s);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t u;
      std::memcpy(&u, p, 4);
      return normalized ? float(double(u) / 4294967295.0) : float(u);
    }
    default: return 0.0f;
  }
}

bool index_type(int t) {
  return t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
         t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
}

uint32_t read_index(const uint8_t* p, int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t s;
      std::memcpy(&s, p, 2);
      return s;
    }
    default: {
      uint32_t u;
      std::memcpy(&u, p, 4);
      return u;
    }
  }
}

}  // namespace

void AccessorReader::fail(const std::string& field, const std::string& msg) const {
  throw InputError(InputError::Kind::Invalid, name_ + ": " + field, msg);
}

AccessorReader::Range AccessorReader::view_range(int bvi, size_t offset, size_t count, size_t elem, bool allow_stride,
                                                 const std::string& field) const {
  if (bvi < 0 || bvi >= int(m_.bufferViews.size())) fail(field + ".bufferView", "missing or out of range");
  const tinygltf::BufferView& bv = m_.bufferViews[bvi];
  const std::string bvf = idx("bufferViews", bvi);
  if (bv.buffer < 0 || bv.buffer >= int(m_.buffers.size())) fail(bvf + ".buffer", "out of range");
  const tinygltf::Buffer& buf = m_.buffers[bv.buffer];
  const size_t stride = (allow_stride && bv.byteStride) ? bv.byteStride : elem;
  if (stride < elem) fail(bvf + ".byteStride", "smaller than one element (" + std::to_string(elem) + " bytes)");
  // Checked arithmetic: hostile counts must not overflow into a small size.
  u128 end = u128(offset);
  if (count > 0) end += u128(count - 1) * stride + elem;
  if (end > bv.byteLength)
    fail(field, "count " + std::to_string(count) + " with offset " + std::to_string(offset) + " overruns " + bvf +
                    " (" + std::to_string(bv.byteLength) + " bytes)");
  if (u128(bv.byteOffset) + bv.byteLength > buf.data.size())
    fail(bvf, "overruns " + idx("buffers", bv.buffer) + " (" + std::to_string(buf.data.size()) + " bytes loaded)");
  return {buf.data.data() + bv.byteOffset + offset, stride};
}

size_t AccessorReader::count(int ai, const std::string& field) const {
  if (ai < 0 || ai >= int(m_.accessors.size())) fail(field, "accessor index " + std::to_string(ai) + " out of range");
  return m_.accessors[ai].count;
}

void AccessorReader::check_range(int ai, const std::string& field) const {
  if (ai < 0 || ai >= int(m_.accessors.size())) fail(field, "accessor index " + std::to_string(ai) + " out of range");
  const tinygltf::Accessor& a = m_.accessors[ai];
  const std::string af = idx("accessors", ai);
  const int n = tinygltf::GetNumComponentsInType(uint32_t(a.type));
  const int csize = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
  if (n <= 0 || csize <= 0) return;  // the reader names these when it reads
  if (a.bufferView >= 0) {
    (void)view_range(a.bufferView, a.byteOffset, a.count, size_t(csize) * size_t(n), true, af);
  } else {
    if (!a.sparse.isSparse) fail(af + ".bufferView", "missing (allowed only for sparse accessors)");
    if (a.count > kMaxImplicitCount) fail(af + ".count", "too large for an accessor without a bufferView");
  }
}

int AccessorReader::component_type(int ai, const std::string& field) const {
  if (ai < 0 || ai >= int(m_.accessors.size())) fail(field, "accessor index " + std::to_string(ai) + " out of range");
  return m_.accessors[ai].componentType;
}

void AccessorReader::for_each_sparse(int ai, size_t elem,
                                     const std::function<void(uint32_t, const uint8_t*)>& put) const {
  const tinygltf::Accessor& a = m_.accessors[ai];
  const std::string sf = idx("accessors", ai) + ".sparse";
  const size_t sc = a.sparse.count < 0 ? 0 : size_t(a.sparse.count);
  if (a.sparse.count < 1 || sc > a.count) fail(sf + ".count", "must be in [1, accessor count]");
  const int it = a.sparse.indices.componentType;
  if (!index_type(it)) fail(sf + ".indices.componentType", "must be unsigned byte, short or int");
  if (a.sparse.indices.byteOffset < 0 || a.sparse.values.byteOffset < 0) fail(sf, "negative byteOffset");
  const size_t isize = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(it)));
  // Sparse views are tightly packed (byteStride must not be set on them).
  const Range ir = view_range(a.sparse.indices.bufferView, size_t(a.sparse.indices.byteOffset), sc, isize, false,
                              sf + ".indices");
  const Range vr = view_range(a.sparse.values.bufferView, size_t(a.sparse.values.byteOffset), sc, elem, false,
                              sf + ".values");
  int64_t prev = -1;
  for (size_t k = 0; k < sc; ++k) {
    const uint32_t target = read_index(ir.data + k * isize, it);
    if (target >= a.count) fail(sf + ".indices", "index " + std::to_string(target) + " out of range");
    if (int64_t(target) <= prev) fail(sf + ".indices", "indices must be strictly increasing");
    prev = target;
    put(target, vr.data + k * elem);
  }
}

std::vector<float> AccessorReader::floats(int ai, const std::string& field, int ncomp, int ncomp_alt,
                                          int* out_ncomp) const {
  if (ai < 0 || ai >= int(m_.accessors.size())) fail(field, "accessor index " + std::to_string(ai) + " out of range");
  const tinygltf::Accessor& a = m_.accessors[ai];
  const std::string af = idx("accessors", ai);
  // SCALAR, VEC2, VEC3, VEC4 only: a MAT2 also has four components but is not a VEC4.
  auto type_code = [](int c) { return c == 1 ? TINYGLTF_TYPE_SCALAR : c; };
  if (a.type != type_code(ncomp) && (ncomp_alt == 0 || a.type != type_code(ncomp_alt)))
    fail(af + ".type", "unexpected accessor type for " + field);
  const int n = tinygltf::GetNumComponentsInType(uint32_t(a.type));
  const int csize = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
  if (csize <= 0 || a.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE) fail(af + ".componentType", "invalid component type");
  if (out_ncomp) *out_ncomp = n;
  const size_t elem = size_t(csize) * size_t(n);

  std::vector<float> out;
  if (a.bufferView >= 0) {
    const Range r = view_range(a.bufferView, a.byteOffset, a.count, elem, true, af);
    out.resize(a.count * size_t(n));
    for (size_t i = 0; i < a.count; ++i) {
      const uint8_t* e = r.data + i * r.stride;
      for (int c = 0; c < n; ++c) out[i * size_t(n) + size_t(c)] = component(e + size_t(c) * size_t(csize), a.componentType, a.normalized);
    }
  } else {
    // No bufferView: all zeros, then the sparse values (glTF 3.6.2.3).
    if (!a.sparse.isSparse) fail(af + ".bufferView", "missing (allowed only for sparse accessors)");
    if (a.count > kMaxImplicitCount) fail(af + ".count", "too large for an accessor without a bufferView");
    out.assign(a.count * size_t(n), 0.0f);
  }

  if (a.sparse.isSparse) {
    for_each_sparse(ai, elem, [&](uint32_t target, const uint8_t* v) {
      for (int c = 0; c < n; ++c)
        out[size_t(target) * size_t(n) + size_t(c)] = component(v + size_t(c) * size_t(csize), a.componentType, a.normalized);
    });
  }
  return out;
}

std::vector<uint32_t> AccessorReader::indices(int ai, const std::string& field) const {
  if (ai < 0 || ai >= int(m_.accessors.size())) fail(field, "accessor index " + std::to_string(ai) + " out of range");
  const tinygltf::Accessor& a = m_.accessors[ai];
  const std::string af = idx("accessors", ai);
  if (a.type != TINYGLTF_TYPE_SCALAR) fail(af + ".type", "unexpected accessor type for " + field);
  if (!index_type(a.componentType)) fail(af + ".componentType", "indices must be unsigned byte, short or int");
  const size_t isize = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType)));
  std::vector<uint32_t> out;
  if (a.bufferView >= 0) {
    const Range r = view_range(a.bufferView, a.byteOffset, a.count, isize, true, af);
    out.resize(a.count);
    for (size_t i = 0; i < a.count; ++i) out[i] = read_index(r.data + i * r.stride, a.componentType);
  } else {
    if (!a.sparse.isSparse) fail(af + ".bufferView", "missing (allowed only for sparse accessors)");
    if (a.count > kMaxImplicitCount) fail(af + ".count", "too large for an accessor without a bufferView");
    out.assign(a.count, 0u);
  }
  if (a.sparse.isSparse)
    for_each_sparse(ai, isize, [&](uint32_t target, const uint8_t* v) { out[target] = read_index(v, a.componentType); });
  return out;
}

}  // namespace tessera::gltf
