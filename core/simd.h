#pragma once
/// Lanes for the traversal kernels: vfloat<W, Isa> is W floats processed by
/// one instruction set, vmask<W, Isa> the result of comparing them. Every
/// kernel is a template on the ISA tag, so the tests run the scalar reference
/// and each vector path the compiler was allowed to emit (-march) on the same
/// rays; the renderer uses the widest one compiled in.
///
/// min/max follow SSE's rule on NaN: min(a, b) and max(a, b) return b when
/// either is NaN. The slab test relies on it (an axis whose distance is NaN,
/// 0·inf, must constrain nothing), so the scalar lanes implement the same
/// rule instead of calling std::min.
#include <bit>
#include <cstdint>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace tessera {
namespace isa {
struct Scalar {
  static constexpr const char* name = "scalar";
};
struct Sse {
  static constexpr const char* name = "sse2";
};
struct Avx2 {
  static constexpr const char* name = "avx2";
};
struct Avx512 {
  static constexpr const char* name = "avx512";
};

#if defined(__SSE2__)
inline constexpr bool kSse = true;
#else
inline constexpr bool kSse = false;
#endif
#if defined(__AVX2__)
inline constexpr bool kAvx2 = true;
#else
inline constexpr bool kAvx2 = false;
#endif
#if defined(__AVX512F__) && defined(__AVX512VL__)
inline constexpr bool kAvx512 = true;
#else
inline constexpr bool kAvx512 = false;
#endif
}  // namespace isa

template <int W, class Isa>
struct vfloat;
template <int W, class Isa>
struct vmask;

// ---------------------------------------------------------------------------
// Scalar lanes: plain loops, the reference for every vector path.
// ---------------------------------------------------------------------------
template <int W>
struct vmask<W, isa::Scalar> {
  uint32_t bits = 0;
  friend vmask operator&(vmask a, vmask b) { return {a.bits & b.bits}; }
  friend vmask operator|(vmask a, vmask b) { return {a.bits | b.bits}; }
  [[nodiscard]] vmask and_not(vmask b) const { return {bits & ~b.bits}; }  ///< this & ~b
  [[nodiscard]] uint32_t to_bits() const { return bits; }
};

template <int W>
struct vfloat<W, isa::Scalar> {
  using mask = vmask<W, isa::Scalar>;
  float v[W];

  static vfloat load(const float* p) {
    vfloat r;
    for (int i = 0; i < W; ++i) r.v[i] = p[i];
    return r;
  }
  static vfloat broadcast(float x) {
    vfloat r;
    for (int i = 0; i < W; ++i) r.v[i] = x;
    return r;
  }
  void store(float* p) const {
    for (int i = 0; i < W; ++i) p[i] = v[i];
  }
  template <class F>
  static vfloat map2(vfloat a, vfloat b, F f) {
    vfloat r;
    for (int i = 0; i < W; ++i) r.v[i] = f(a.v[i], b.v[i]);
    return r;
  }
  template <class F>
  static mask cmp(vfloat a, vfloat b, F f) {
    uint32_t m = 0;
    for (int i = 0; i < W; ++i) m |= uint32_t(f(a.v[i], b.v[i])) << i;
    return {m};
  }
  friend vfloat operator+(vfloat a, vfloat b) { return map2(a, b, [](float x, float y) { return x + y; }); }
  friend vfloat operator-(vfloat a, vfloat b) { return map2(a, b, [](float x, float y) { return x - y; }); }
  friend vfloat operator*(vfloat a, vfloat b) { return map2(a, b, [](float x, float y) { return x * y; }); }
  friend vfloat operator/(vfloat a, vfloat b) { return map2(a, b, [](float x, float y) { return x / y; }); }
  friend vfloat vmin(vfloat a, vfloat b) { return map2(a, b, [](float x, float y) { return x < y ? x : y; }); }
  friend vfloat vmax(vfloat a, vfloat b) { return map2(a, b, [](float x, float y) { return x > y ? x : y; }); }
  friend vfloat vabs(vfloat a) {
    for (int i = 0; i < W; ++i) a.v[i] = std::bit_cast<float>(std::bit_cast<uint32_t>(a.v[i]) & 0x7fffffffu);
    return a;
  }
  friend mask operator<(vfloat a, vfloat b) { return cmp(a, b, [](float x, float y) { return x < y; }); }
  friend mask operator<=(vfloat a, vfloat b) { return cmp(a, b, [](float x, float y) { return x <= y; }); }
  friend mask operator>(vfloat a, vfloat b) { return cmp(a, b, [](float x, float y) { return x > y; }); }
  friend mask operator>=(vfloat a, vfloat b) { return cmp(a, b, [](float x, float y) { return x >= y; }); }
  friend mask operator==(vfloat a, vfloat b) { return cmp(a, b, [](float x, float y) { return x == y; }); }
  /// m ? a : b per lane
  friend vfloat select(mask m, vfloat a, vfloat b) {
    for (int i = 0; i < W; ++i)
      if (m.bits >> i & 1u) b.v[i] = a.v[i];
    return b;
  }
};

#if defined(__SSE2__)
// ---------------------------------------------------------------------------
// SSE2: 4 lanes.
// ---------------------------------------------------------------------------
template <>
struct vmask<4, isa::Sse> {
  __m128 m;
  friend vmask operator&(vmask a, vmask b) { return {_mm_and_ps(a.m, b.m)}; }
  friend vmask operator|(vmask a, vmask b) { return {_mm_or_ps(a.m, b.m)}; }
  [[nodiscard]] vmask and_not(vmask b) const { return {_mm_andnot_ps(b.m, m)}; }
  [[nodiscard]] uint32_t to_bits() const { return uint32_t(_mm_movemask_ps(m)); }
};

template <>
struct vfloat<4, isa::Sse> {
  using mask = vmask<4, isa::Sse>;
  __m128 v;
  static vfloat load(const float* p) { return {_mm_load_ps(p)}; }
  static vfloat broadcast(float x) { return {_mm_set1_ps(x)}; }
  void store(float* p) const { _mm_store_ps(p, v); }
  friend vfloat operator+(vfloat a, vfloat b) { return {_mm_add_ps(a.v, b.v)}; }
  friend vfloat operator-(vfloat a, vfloat b) { return {_mm_sub_ps(a.v, b.v)}; }
  friend vfloat operator*(vfloat a, vfloat b) { return {_mm_mul_ps(a.v, b.v)}; }
  friend vfloat operator/(vfloat a, vfloat b) { return {_mm_div_ps(a.v, b.v)}; }
  friend vfloat vmin(vfloat a, vfloat b) { return {_mm_min_ps(a.v, b.v)}; }
  friend vfloat vmax(vfloat a, vfloat b) { return {_mm_max_ps(a.v, b.v)}; }
  friend vfloat vabs(vfloat a) { return {_mm_and_ps(a.v, _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff)))}; }
  friend mask operator<(vfloat a, vfloat b) { return {_mm_cmplt_ps(a.v, b.v)}; }
  friend mask operator<=(vfloat a, vfloat b) { return {_mm_cmple_ps(a.v, b.v)}; }
  friend mask operator>(vfloat a, vfloat b) { return {_mm_cmpgt_ps(a.v, b.v)}; }
  friend mask operator>=(vfloat a, vfloat b) { return {_mm_cmpge_ps(a.v, b.v)}; }
  friend mask operator==(vfloat a, vfloat b) { return {_mm_cmpeq_ps(a.v, b.v)}; }
  friend vfloat select(mask m, vfloat a, vfloat b) { return {_mm_or_ps(_mm_and_ps(m.m, a.v), _mm_andnot_ps(m.m, b.v))}; }
};
#endif

#if defined(__AVX2__)
// ---------------------------------------------------------------------------
// AVX2: 8 lanes.
// ---------------------------------------------------------------------------
template <>
struct vmask<8, isa::Avx2> {
  __m256 m;
  friend vmask operator&(vmask a, vmask b) { return {_mm256_and_ps(a.m, b.m)}; }
  friend vmask operator|(vmask a, vmask b) { return {_mm256_or_ps(a.m, b.m)}; }
  [[nodiscard]] vmask and_not(vmask b) const { return {_mm256_andnot_ps(b.m, m)}; }
  [[nodiscard]] uint32_t to_bits() const { return uint32_t(_mm256_movemask_ps(m)); }
};

template <>
struct vfloat<8, isa::Avx2> {
  using mask = vmask<8, isa::Avx2>;
  __m256 v;
  static vfloat load(const float* p) { return {_mm256_load_ps(p)}; }
  static vfloat broadcast(float x) { return {_mm256_set1_ps(x)}; }
  void store(float* p) const { _mm256_store_ps(p, v); }
  friend vfloat operator+(vfloat a, vfloat b) { return {_mm256_add_ps(a.v, b.v)}; }
  friend vfloat operator-(vfloat a, vfloat b) { return {_mm256_sub_ps(a.v, b.v)}; }
  friend vfloat operator*(vfloat a, vfloat b) { return {_mm256_mul_ps(a.v, b.v)}; }
  friend vfloat operator/(vfloat a, vfloat b) { return {_mm256_div_ps(a.v, b.v)}; }
  friend vfloat vmin(vfloat a, vfloat b) { return {_mm256_min_ps(a.v, b.v)}; }
  friend vfloat vmax(vfloat a, vfloat b) { return {_mm256_max_ps(a.v, b.v)}; }
  friend vfloat vabs(vfloat a) { return {_mm256_and_ps(a.v, _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff)))}; }
  friend mask operator<(vfloat a, vfloat b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)}; }
  friend mask operator<=(vfloat a, vfloat b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)}; }
  friend mask operator>(vfloat a, vfloat b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ)}; }
  friend mask operator>=(vfloat a, vfloat b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ)}; }
  friend mask operator==(vfloat a, vfloat b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_EQ_OQ)}; }
  friend vfloat select(mask m, vfloat a, vfloat b) { return {_mm256_blendv_ps(b.v, a.v, m.m)}; }
};
#endif

#if defined(__AVX512F__) && defined(__AVX512VL__)
// ---------------------------------------------------------------------------
// AVX-512 (VL) on 8 lanes: same registers as AVX2, but compares write mask
// registers and the child order uses compress-store.
// ---------------------------------------------------------------------------
template <>
struct vmask<8, isa::Avx512> {
  __mmask8 m;
  friend vmask operator&(vmask a, vmask b) { return {__mmask8(a.m & b.m)}; }
  friend vmask operator|(vmask a, vmask b) { return {__mmask8(a.m | b.m)}; }
  [[nodiscard]] vmask and_not(vmask b) const { return {__mmask8(m & ~b.m)}; }
  [[nodiscard]] uint32_t to_bits() const { return uint32_t(m); }
};

template <>
struct vfloat<8, isa::Avx512> {
  using mask = vmask<8, isa::Avx512>;
  __m256 v;
  static vfloat load(const float* p) { return {_mm256_load_ps(p)}; }
  static vfloat broadcast(float x) { return {_mm256_set1_ps(x)}; }
  void store(float* p) const { _mm256_store_ps(p, v); }
  friend vfloat operator+(vfloat a, vfloat b) { return {_mm256_add_ps(a.v, b.v)}; }
  friend vfloat operator-(vfloat a, vfloat b) { return {_mm256_sub_ps(a.v, b.v)}; }
  friend vfloat operator*(vfloat a, vfloat b) { return {_mm256_mul_ps(a.v, b.v)}; }
  friend vfloat operator/(vfloat a, vfloat b) { return {_mm256_div_ps(a.v, b.v)}; }
  friend vfloat vmin(vfloat a, vfloat b) { return {_mm256_min_ps(a.v, b.v)}; }
  friend vfloat vmax(vfloat a, vfloat b) { return {_mm256_max_ps(a.v, b.v)}; }
  friend vfloat vabs(vfloat a) { return {_mm256_and_ps(a.v, _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff)))}; }
  friend mask operator<(vfloat a, vfloat b) { return {_mm256_cmp_ps_mask(a.v, b.v, _CMP_LT_OQ)}; }
  friend mask operator<=(vfloat a, vfloat b) { return {_mm256_cmp_ps_mask(a.v, b.v, _CMP_LE_OQ)}; }
  friend mask operator>(vfloat a, vfloat b) { return {_mm256_cmp_ps_mask(a.v, b.v, _CMP_GT_OQ)}; }
  friend mask operator>=(vfloat a, vfloat b) { return {_mm256_cmp_ps_mask(a.v, b.v, _CMP_GE_OQ)}; }
  friend mask operator==(vfloat a, vfloat b) { return {_mm256_cmp_ps_mask(a.v, b.v, _CMP_EQ_OQ)}; }
  friend vfloat select(mask m, vfloat a, vfloat b) { return {_mm256_mask_blend_ps(m.m, b.v, a.v)}; }
};
#endif

}  // namespace tessera
