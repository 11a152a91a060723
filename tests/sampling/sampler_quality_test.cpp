// Quality of the randomized samplers: the fast paths keep what they claim.
//  - Sobol matrices and the base-2 hash scramble (exact properties);
//  - sobol-owen: elementary intervals for power-of-two sample counts, the
//    64-bit index, padding;
//  - fast halton-owen: exact per-digit stratification (on the integer
//    digits, free of float rounding), the hashed tail, the same variance as
//    pbrt's exact Owen loop;
//  - bias (z-scores over many randomizations) and convergence (RMSE slopes,
//    printed) for every randomized sampler.
#include "sampling/sampler.h"

#include "sampling/base2_scramble.h"
#include "sampling/halton_sampler.h"
#include "sampling/owen_scrambling.h"
#include "lab/halton_owen_pbrt.h"
#include "core/pcg32.h"
#include "sampling/radical_inverse.h"
#include "sampling/sobol_matrices.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <numeric>
#include <string>
#include <vector>

namespace tessera {
namespace {

constexpr uint64_t k2p32 = uint64_t{1} << 32;

// ---------------------------------------------------------------------------
// Sobol matrices and base-2 scrambling
// ---------------------------------------------------------------------------

TEST(SobolMatrices, KnownSequences) {
  // Dimension 1: van der Corput; dimension 2 in natural (not Gray-code) order.
  const double second[] = {0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875};
  for (uint32_t i = 0; i < 8; ++i) {
    EXPECT_EQ(sobol_reference(0, i), reverse_bits32(i));
    EXPECT_EQ(double(sobol_reference(1, i)) * 0x1p-32, second[i]) << i;
  }
  // Direction numbers are odd multiples of their place (m_k odd, m_k < 2^k).
  for (int c = 0; c < kSobolDims; ++c)
    for (int k = 0; k < 32; ++k) EXPECT_EQ(kSobolDirections[c][k] >> (31 - k), (kSobolDirections[c][k] >> (31 - k)) | 1u);
}

TEST(SobolMatrices, ByteTablesMatchTheMatrixProduct) {
  Pcg32 rng(1, 2);
  for (int c = 0; c < kSobolDims; ++c)
    for (int i = 0; i < 20000; ++i) {
      const uint32_t index = i < 1000 ? uint32_t(i) : rng.next_u32();
      ASSERT_EQ(sobol_reversed(c, reverse_bits32(index)), reverse_bits32(sobol_reference(c, index))) << c << " " << index;
    }
}

TEST(SobolMatrices, UnscrambledFirstTwoDimensionsAreZeroMTwoNets) {
  // Any aligned block of 2^m points: every 2^a x 2^(m-a) box holds one point.
  for (int m = 1; m <= 10; ++m)
    for (uint32_t block : {0u, 5u}) {
      for (int a = 0; a <= m; ++a) {
        std::vector<int> count(size_t(1) << m, 0);
        for (uint32_t i = block << m; i < (block + 1) << m; ++i) {
          const uint64_t x = uint64_t(sobol_reference(0, i)) >> (32 - a);  // 64-bit: a shift by 32 is defined
          const uint64_t y = uint64_t(sobol_reference(1, i)) >> (32 - (m - a));
          ++count[(size_t(x) << (m - a)) | y];
        }
        ASSERT_TRUE(std::all_of(count.begin(), count.end(), [](int n) { return n == 1; })) << m << " " << a;
      }
    }
}

TEST(Base2Scramble, NestedScrambleKeepsPrefixesAndIsABijection) {
  Pcg32 rng(3, 4);
  for (int trial = 0; trial < 20000; ++trial) {
    const uint32_t seed = rng.next_u32(), x = rng.next_u32();
    const int k = int(rng.next_u32() % 33);
    // y shares x's top k bits, then differs right below them.
    const uint32_t keep = k == 0 ? 0u : ~0u << (32 - k);
    uint32_t y = (x & keep) | (rng.next_u32() & ~keep);
    if (k < 32) y = (y & ~(1u << (31 - k))) | (~x & (1u << (31 - k)));
    const uint32_t sx = nested_uniform_scramble(x, seed), sy = nested_uniform_scramble(y, seed);
    ASSERT_EQ(sx & keep, sy & keep);  // same cell in, same cell out
    if (k < 32) {
      ASSERT_NE((sx ^ sy) & (1u << (31 - k)), 0u);  // split where the inputs split
    }
  }
  // A bijection on 16-bit prefixes (all 65536 top halves reached once).
  std::vector<bool> seen(1 << 16, false);
  for (uint32_t hi = 0; hi < (1u << 16); ++hi) {
    const uint32_t s = nested_uniform_scramble(hi << 16, 0x1234567u) >> 16;
    ASSERT_FALSE(seen[s]);
    seen[s] = true;
  }
}

TEST(Base2Scramble, FractionToFloatIsExactTruncation) {
  std::vector<uint32_t> xs = {0, 1, 2, 255, 256, (1u << 24) - 1, 1u << 24, (1u << 24) + 1, (1u << 31) - 1, 1u << 31,
                              (1u << 31) + 255, (1u << 31) + 256, ~0u, ~0u - 255, ~0u - 256};
  for (int k = 0; k < 32; ++k) xs.push_back((1u << k) - 1), xs.push_back(1u << k), xs.push_back((1u << k) + 1);
  Pcg32 rng(5, 6);
  for (int i = 0; i < 100000; ++i) xs.push_back(rng.next_u32() >> (rng.next_u32() % 32));
  for (size_t i = 0; i + 4 <= xs.size(); i += 4) {
    const U32x4 v = {xs[i], xs[i + 1], xs[i + 2], xs[i + 3]};
    const F32x4 f4 = fraction_to_float(v);
    for (int l = 0; l < 4; ++l) {
      const uint32_t x = xs[i + l];
      const float f = fraction_to_float(x);
      ASSERT_LT(f, 1.0f);
      ASSERT_LE(double(f), double(x) * 0x1p-32) << x;                          // rounded toward zero
      ASSERT_GT(double(f), double(x) * 0x1p-32 * (1 - 0x1p-23) - 0x1p-60) << x;  // by less than an ulp
      for (int bits = 0; bits <= 24; ++bits)  // dyadic cells are the integer's
        ASSERT_EQ(uint64_t(std::floor(double(f) * std::ldexp(1.0, bits))), uint64_t(x) >> (32 - bits)) << x;
      // The vector version may keep one bit fewer (never more), and never crosses a cell of <= 2^23.
      ASSERT_LE(f4[l], f) << x;
      for (int bits = 0; bits <= 23; ++bits)
        ASSERT_EQ(uint64_t(std::floor(double(f4[l]) * std::ldexp(1.0, bits))), uint64_t(x) >> (32 - bits)) << x;
    }
  }
}

// ---------------------------------------------------------------------------
// Radical inverse base 3 and the Halton pixel offset (fast paths)
// ---------------------------------------------------------------------------

TEST(RadicalInverseBase3, BitIdenticalToTheDigitLoop) {
  std::vector<uint64_t> as = {0, 1, 2, 3, 242, 243, 244, 59048, 59049, uint64_t(1) << 40, (uint64_t(1) << 40) - 1,
                              ~0ull, ~0ull / 3};
  for (uint64_t p = 1; p < (uint64_t(1) << 62); p *= 3) as.push_back(p - 1), as.push_back(p), as.push_back(p + 1);
  Pcg32 rng(7, 8);
  for (int i = 0; i < 100000; ++i) as.push_back(((uint64_t(rng.next_u32()) << 32) | rng.next_u32()) >> (rng.next_u32() % 64));
  for (uint64_t a : as) ASSERT_EQ(radical_inverse_base3(a), radical_inverse(1, a)) << a;
}

TEST(HaltonMapping, PixelOffsetTablesMatchTheCrtFormula) {
  const auto multiplicative_inverse = [](int64_t a, int64_t n) {
    for (int64_t x = 1; x < n; ++x)
      if ((a * x) % n == 1) return uint64_t(x);
    return uint64_t(0);
  };
  for (glm::ivec2 res : {glm::ivec2(1, 1), glm::ivec2(500, 500), glm::ivec2(33, 7), glm::ivec2(1, 300)}) {
    const HaltonPixelMapping m(res.x, res.y);
    const glm::ivec2 sc = m.base_scales(), ex = m.base_exponents();
    const uint64_t stride = m.stride();
    for (int y = -130; y < 260; y += 7)
      for (int x = -130; x < 260; x += 3) {
        const int px = ((x % 128) + 128) % 128, py = ((y % 128) + 128) % 128;
        uint64_t expected = 0;
        if (stride > 1) {
          const uint64_t dx = inverse_radical_inverse(uint64_t(px), 2, ex.x);
          const uint64_t dy = inverse_radical_inverse(uint64_t(py), 3, ex.y);
          expected = (dx * (stride / sc.x) * (sc.x > 1 ? multiplicative_inverse(sc.y, sc.x) : 0) +
                      dy * (stride / sc.y) * (sc.y > 1 ? multiplicative_inverse(sc.x, sc.y) : 0)) %
                     stride;
        }
        ASSERT_EQ(m.pixel_offset({x, y}), expected) << res.x << "x" << res.y << " (" << x << "," << y << ")";
      }
  }
}

// ---------------------------------------------------------------------------
// Stratification helpers
// ---------------------------------------------------------------------------

/// Every 2^a x 2^(m-a) box of [0,1)^2 holds exactly one of the 2^m points.
/// Exact: the samplers' dyadic floats carry their integer's cells.
bool is_zero_m_two_net(const std::vector<glm::vec2>& pts, int m, std::string* why) {
  if (pts.size() != (size_t(1) << m)) return false;
  for (int a = 0; a <= m; ++a) {
    std::vector<int> count(pts.size(), 0);
    for (const glm::vec2 p : pts) {
      const auto cx = uint64_t(double(p.x) * std::ldexp(1.0, a));
      const auto cy = uint64_t(double(p.y) * std::ldexp(1.0, m - a));
      ++count[(cx << (m - a)) | cy];
    }
    if (!std::all_of(count.begin(), count.end(), [](int n) { return n == 1; })) {
      *why = "boxes 2^" + std::to_string(a) + " x 2^" + std::to_string(m - a);
      return false;
    }
  }
  return true;
}

/// Values fill the 2^m dyadic intervals once each.
bool is_stratified_1d(const std::vector<float>& v, int m) {
  std::vector<int> count(size_t(1) << m, 0);
  for (float x : v) ++count[size_t(double(x) * std::ldexp(1.0, m))];
  return std::all_of(count.begin(), count.end(), [](int n) { return n == 1; });
}

// ---------------------------------------------------------------------------
// sobol-owen
// ---------------------------------------------------------------------------

TEST(SobolOwen, AlignedPowerOfTwoBlocksAreNetsInEachGroupsFirstTwoDims) {
  SobolOwenSampler s(SamplerSetup{SamplerType::SobolOwen, 42, 640, 480});
  for (glm::ivec2 pixel : {glm::ivec2(0, 0), glm::ivec2(317, 211), glm::ivec2(-5, 9000)})
    for (int m = 0; m <= 12; ++m)
      for (uint64_t block : std::initializer_list<uint64_t>{0, 1, 7, (k2p32 >> 12) - 1, k2p32, uint64_t(1) << 50}) {
        const uint64_t start = block << m;
        if (m == 12 && block == (k2p32 >> 12) - 1) continue;  // the same block as m=12's k2p32 - 4096 start below
        std::vector<glm::vec2> film, group1;
        std::vector<std::vector<float>> comps(4);
        for (uint64_t i = start; i < start + (uint64_t(1) << m); ++i) {
          s.start_pixel_sample(pixel, i);
          film.push_back(s.get_pixel2d());
          const glm::vec2 d23 = s.get2d();
          comps[0].push_back(film.back().x);
          comps[1].push_back(film.back().y);
          comps[2].push_back(d23.x);
          comps[3].push_back(d23.y);
          s.start_pixel_sample(pixel, i, 4);  // group 1: dims 4, 5
          group1.push_back(s.get2d());
        }
        std::string why;
        ASSERT_TRUE(is_zero_m_two_net(film, m, &why)) << "film offset, m=" << m << " start " << start << " " << why;
        ASSERT_TRUE(is_zero_m_two_net(group1, m, &why)) << "dims 4,5, m=" << m << " start " << start << " " << why;
        for (int c = 0; c < 4; ++c) ASSERT_TRUE(is_stratified_1d(comps[c], m)) << "dim " << c << " m=" << m;
      }
}

TEST(SobolOwen, SixtyFourBitIndicesAreFreshPointsInRange) {
  SobolOwenSampler s(SamplerSetup{SamplerType::SobolOwen, 7, 64, 64});
  for (uint64_t base : std::initializer_list<uint64_t>{k2p32 - 3, k2p32, 5 * k2p32 + 11, uint64_t(1) << 63, ~uint64_t(0) - 40}) {
    for (uint64_t i = base; i < base + 32 && i >= base; ++i) {
      s.start_pixel_sample({3, 4}, i);
      const glm::vec2 p = s.get_pixel2d();
      ASSERT_TRUE(p.x >= 0 && p.x < 1 && p.y >= 0 && p.y < 1);
      for (int d = 2; d < 64; ++d) {
        const float v = s.get1d();
        ASSERT_TRUE(v >= 0 && v < 1) << i << " dim " << d;
      }
      // i and i - 2^32 share the low index bits but not the randomization.
      const glm::vec2 here = s.get2d();
      s.start_pixel_sample({3, 4}, i - k2p32, 64);
      ASSERT_NE(here, s.get2d()) << i;
    }
  }
}

TEST(SobolOwen, PaddedGroupsAreIndependentPoints) {
  // Groups have their own shuffles: without them, groups would take the same
  // Sobol point index, and group 1's first coordinate would be a fixed nested
  // permutation of group 0's (all 4096 pairs on a 16-cell "graph" of a
  // 16 x 16 grid). Independent points fill the grid evenly.
  SobolOwenSampler s(SamplerSetup{SamplerType::SobolOwen, 99, 64, 64});
  constexpr int kN = 4096;
  for (int other_dim : {4, 5, 28}) {
    std::vector<int> grid(256, 0);
    for (int i = 0; i < kN; ++i) {
      s.start_pixel_sample({1, 1}, uint64_t(i), other_dim);
      const float v = s.get1d();
      s.start_pixel_sample({1, 1}, uint64_t(i));
      const float u = s.get_pixel2d().x;
      ++grid[size_t(u * 16) * 16 + size_t(v * 16)];
    }
    double chi2 = 0;
    for (int c : grid) chi2 += (c - kN / 256.0) * (c - kN / 256.0) / (kN / 256.0);
    EXPECT_LT(chi2, 345.0) << "dim 0 vs dim " << other_dim;  // chi^2(255) at p ~ 1e-4
  }
}

// ---------------------------------------------------------------------------
// Fast halton-owen
// ---------------------------------------------------------------------------

uint64_t ipow(uint64_t b, int k) {
  uint64_t p = 1;
  while (k-- > 0) p *= b;
  return p;
}

TEST(FastHaltonOwen, GroupLayoutCoversTheFloatDigits) {
  for (int i = 2; i < kPrimeTableSize; ++i) {
    const OwenBaseInfo& info = kOwenBaseInfo[i];
    ASSERT_GE(info.group_digits[0], 1);
    ASSERT_EQ(info.exact_digits, info.group_digits[0] + info.group_digits[1]);
    ASSERT_LE(info.exact_digits, info.float_digits);
    ASSERT_GE(info.exact_digits, std::min(2, info.float_digits)) << kPrimes[i];
    ASSERT_GE(ipow(uint64_t(kPrimes[i]), info.exact_digits), 4489u) << kPrimes[i];  // the documented floor
    ASSERT_LE(ipow(uint64_t(kPrimes[i]), info.group_digits[0]), std::max<uint64_t>(4096, uint64_t(kPrimes[i])));
    ASSERT_LE(ipow(uint64_t(kPrimes[i]), info.group_digits[1]), std::max<uint64_t>(1024, uint64_t(kPrimes[i])));
  }
  for (int i = 2; i < 18; ++i) EXPECT_GE(ipow(uint64_t(kPrimes[i]), kOwenBaseInfo[i].exact_digits), 50653u) << i;
}

TEST(FastHaltonOwen, EveryExactDigitIsStratifiedForAnyIndexLength) {
  // N = b^k consecutive samples of a pixel (Halton indices offset + i*stride,
  // stride coprime to b) must put one point in each of the b^k cells of the
  // first k output digits, for every k up to exact_digits, whether the
  // indices are short (pixel (0,0) has offset 0: index 0 has no digits at
  // all) or need 64-bit division.
  const HaltonPixelMapping mapping(640, 480);
  for (uint64_t seed : {0ull, 12345ull}) {
    const auto table = OwenFastTable::shared(mix_bits(seed));
    for (int dim : {2, 3, 4, 6, 12, 30, 60, 100, 999}) {
      const auto base = uint64_t(kPrimes[dim]);
      const OwenBaseInfo& info = kOwenBaseInfo[dim];
      for (int k = 1; k <= info.exact_digits; ++k) {
        const uint64_t n = ipow(base, k);
        if (n > 400000) break;
        const uint64_t below = ipow(base, info.exact_digits - k);
        for (glm::ivec2 pixel : {glm::ivec2(0, 0), glm::ivec2(123, 77)})
          for (uint64_t start : std::initializer_list<uint64_t>{0, 977, k2p32 + 5}) {
            std::vector<bool> hit(n, false);
            const uint64_t offset = mapping.pixel_offset(pixel);
            for (uint64_t i = start; i < start + n; ++i) {
              const uint64_t top = owen_fast_exact_digits(offset + i * mapping.stride(), table->dim(dim)) / below;
              ASSERT_LT(top, n);
              ASSERT_FALSE(hit[top]) << "dim " << dim << " k " << k << " start " << start << " seed " << seed;
              hit[top] = true;
            }
          }
      }
    }
  }
}

TEST(FastHaltonOwen, DeeperDigitsOfDifferentCellsAreIndependent) {
  // Two indices in different group-0 cells but with the same group-1 digits
  // must get independent group-1 outputs (the per-cell shift; Owen: different
  // subtrees), while two in the same cell with different group-1 digits
  // always differ there (a permutation). Counted over many seeds.
  constexpr int kSeeds = 400;
  for (int dim : {2, 3, 18}) {
    const OwenBaseInfo& info = kOwenBaseInfo[dim];
    const uint64_t size0 = ipow(uint64_t(kPrimes[dim]), info.group_digits[0]);
    const uint64_t size1 = ipow(uint64_t(kPrimes[dim]), info.group_digits[1]);
    ASSERT_GT(info.group_digits[1], 0);
    int same_other_cell = 0, same_same_cell = 0;
    for (int k = 0; k < kSeeds; ++k) {
      const auto table = OwenFastTable::shared(mix_bits(uint64_t(k) * 7 + 1));
      const uint64_t a = 5 * size0 + 2;
      const auto deep = [&](uint64_t idx) { return owen_fast_exact_digits(idx, table->dim(dim)) % size1; };
      same_other_cell += deep(a) == deep(a + 1);
      same_same_cell += deep(a) == deep(a + size0);
    }
    EXPECT_EQ(same_same_cell, 0) << "dim " << dim;
    const double expected = double(kSeeds) / double(size1);
    EXPECT_LT(same_other_cell, expected + 5 * std::sqrt(expected) + 2) << "dim " << dim;
  }
}

TEST(FastHaltonOwen, SamplerValuesAreTheDigitsPlusAUniformTail) {
  HaltonOwenSampler s(SamplerSetup{SamplerType::HaltonOwen, 3, 640, 480});
  const auto table = OwenFastTable::shared(mix_bits(3));
  // Bases 67, 101, 179: two exact digits and a tail, and cells (b^2 <= 32041)
  // wide enough for a float to show where in its cell a value lies.
  for (int dim : {18, 25, 40}) {
    const OwenBaseInfo& info = kOwenBaseInfo[dim];
    ASSERT_LT(info.exact_digits, info.float_digits);
    const double cells = double(ipow(uint64_t(kPrimes[dim]), info.exact_digits));
    std::vector<int> histogram(10, 0);
    constexpr int kN = 20000;
    for (int i = 0; i < kN; ++i) {
      s.start_pixel_sample({i % 50, i / 50}, uint64_t(i % 7), dim);
      const float v = s.get1d();
      ASSERT_EQ(v, owen_fast_radical_inverse(table->dim(dim), s.halton_index()));
      const uint64_t digits = owen_fast_exact_digits(s.halton_index(), table->dim(dim));
      const double frac = double(v) * cells - double(digits);  // position inside the finest exact cell
      ASSERT_GT(frac, -0.01);
      ASSERT_LT(frac, 1.01);
      ++histogram[std::clamp(int(frac * 10), 0, 9)];
    }
    double chi2 = 0;
    for (int c : histogram) chi2 += (c - kN / 10.0) * (c - kN / 10.0) / (kN / 10.0);
    EXPECT_LT(chi2, 33.7) << "dim " << dim;  // chi^2(9) at p = 1e-4
  }
}

// ---------------------------------------------------------------------------
// Bias and variance over randomizations
// ---------------------------------------------------------------------------

/// ∫∫ exp(xy) dx dy = Σ_n 1 / ((n+1)^2 n!).
double exp_xy_integral() {
  double s = 0, fact = 1;
  for (int n = 0; n < 30; ++n) {
    if (n > 0) fact *= n;
    s += 1.0 / ((n + 1.0) * (n + 1.0) * fact);
  }
  return s;
}
double exp_xy(glm::vec2 u) { return std::exp(double(u.x) * double(u.y)); }
/// Quarter disk of radius^2 0.7: area 0.7π/4 (discontinuous: tests more than smoothness).
double disk(glm::vec2 u) { return double(u.x) * u.x + double(u.y) * u.y < 0.7 ? 1.0 : 0.0; }

enum class Draw { Film, FirstPair, DeepPair };

/// One estimate of ∫ f over [0,1)^2 from samples [0, n) of one pixel.
template <typename S>
double estimate(S& s, glm::ivec2 pixel, int n, const std::function<double(glm::vec2)>& f, Draw draw) {
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    s.start_pixel_sample(pixel, uint64_t(i), draw == Draw::DeepPair ? 36 : 0);
    sum += f(draw == Draw::Film ? s.get_pixel2d() : s.get2d());
  }
  return sum / n;
}

struct Job {
  int n;
  std::function<double(glm::vec2)> f;
  double truth;
  Draw draw;
};

struct Spread {
  double mean, sd, rmse;
};

/// Runs every job with one fresh sampler per seed (seeds outer, so each
/// seed's tables are built once) and returns each job's mean, standard
/// deviation and RMSE against its truth over the seeds.
template <typename S>
std::vector<Spread> over_seeds(SamplerType type, int n_seeds, const std::vector<Job>& jobs, uint64_t seed_base = 1) {
  std::vector<std::vector<double>> e(jobs.size());
  for (int k = 0; k < n_seeds; ++k) {
    S s(SamplerSetup{type, seed_base + uint64_t(k) * 1000003, 640, 480});
    for (size_t j = 0; j < jobs.size(); ++j) e[j].push_back(estimate(s, {200 + k % 3, 100}, jobs[j].n, jobs[j].f, jobs[j].draw));
  }
  std::vector<Spread> out;
  for (size_t j = 0; j < jobs.size(); ++j) {
    const double mean = std::accumulate(e[j].begin(), e[j].end(), 0.0) / n_seeds;
    double var = 0, mse = 0;
    for (double x : e[j]) var += (x - mean) * (x - mean), mse += (x - jobs[j].truth) * (x - jobs[j].truth);
    out.push_back({mean, std::sqrt(var / (n_seeds - 1)), std::sqrt(mse / n_seeds)});
  }
  return out;
}

const double kDiskArea = 0.7 * M_PI / 4;

template <typename S>
void expect_unbiased(SamplerType type, const char* name) {
  constexpr int kSeeds = 200;
  std::vector<Job> jobs;
  for (int which = 0; which < 2; ++which)
    for (Draw draw : {Draw::Film, Draw::FirstPair, Draw::DeepPair})
      for (int n : {1, 7, 64}) {
        if (draw == Draw::Film && type == SamplerType::HaltonOwen) continue;
        jobs.push_back({n, which ? disk : exp_xy, which ? kDiskArea : exp_xy_integral(), draw});
      }
  const std::vector<Spread> spreads = over_seeds<S>(type, kSeeds, jobs);
  for (size_t j = 0; j < jobs.size(); ++j) {
    const Spread& sp = spreads[j];
    ASSERT_GT(sp.sd, 0.0) << name;
    const double z = (sp.mean - jobs[j].truth) / (sp.sd / std::sqrt(double(kSeeds)));
    EXPECT_LT(std::abs(z), 4.0) << name << " job " << j << " (n " << jobs[j].n << ", draw " << int(jobs[j].draw)
                                << ") mean " << sp.mean << " truth " << jobs[j].truth;
  }
}

TEST(Bias, ZScoresOverRandomizations) {
  // Halton's film offset (dims 0, 1) is never randomized (pbrt): skipped there.
  expect_unbiased<SobolOwenSampler>(SamplerType::SobolOwen, "sobol-owen");
  expect_unbiased<HaltonOwenSampler>(SamplerType::HaltonOwen, "halton-owen");
  expect_unbiased<IndependentSampler>(SamplerType::Independent, "independent");
}

TEST(Variance, FastHaltonOwenMatchesPbrtsOwenLoop) {
  // Owen's variance depends only on the two-point law, which the fast
  // scramble keeps: its spread over seeds must match pbrt's exact loop.
  constexpr int kSeeds = 256;
  std::vector<Job> jobs;
  for (int n : {25, 100})
    for (int which = 0; which < 2; ++which)
      jobs.push_back({n, which ? disk : exp_xy, which ? kDiskArea : exp_xy_integral(), Draw::FirstPair});
  const std::vector<Spread> fast = over_seeds<HaltonOwenSampler>(SamplerType::HaltonOwen, kSeeds, jobs);
  const std::vector<Spread> pbrt = over_seeds<HaltonOwenPbrtSampler>(SamplerType::HaltonOwen, kSeeds, jobs);
  for (size_t j = 0; j < jobs.size(); ++j) {
    const double ratio = (fast[j].sd * fast[j].sd) / (pbrt[j].sd * pbrt[j].sd);
    // F(255, 255) lies in [0.64, 1.56] with probability 0.9995.
    EXPECT_GT(ratio, 0.64) << "job " << j;
    EXPECT_LT(ratio, 1.56) << "job " << j;
  }
}

// ---------------------------------------------------------------------------
// Convergence
// ---------------------------------------------------------------------------

/// Least-squares slope of log(rmse) against log(n).
double slope(const std::vector<int>& ns, const std::vector<double>& rmse) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double k = double(ns.size());
  for (size_t i = 0; i < ns.size(); ++i) {
    const double x = std::log(double(ns[i])), y = std::log(rmse[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

template <typename S>
std::vector<double> rmse_curve(SamplerType type, const std::vector<int>& ns, Draw draw) {
  std::vector<Job> jobs;
  for (int n : ns) jobs.push_back({n, exp_xy, exp_xy_integral(), draw});
  std::vector<double> out;
  for (const Spread& sp : over_seeds<S>(type, 64, jobs, 77)) out.push_back(sp.rmse);
  return out;
}

TEST(Convergence, RmseSlopesOnASmoothIntegrand) {
  const std::vector<int> ns = {16, 32, 64, 128, 256, 512, 1024};
  struct Row {
    const char* name;
    std::vector<double> rmse;
  };
  std::vector<Row> rows = {
      {"independent", rmse_curve<IndependentSampler>(SamplerType::Independent, ns, Draw::FirstPair)},
      {"halton-permute", rmse_curve<HaltonPermuteSampler>(SamplerType::HaltonPermute, ns, Draw::FirstPair)},
      {"halton-owen", rmse_curve<HaltonOwenSampler>(SamplerType::HaltonOwen, ns, Draw::FirstPair)},
      {"halton-owen-pbrt", rmse_curve<HaltonOwenPbrtSampler>(SamplerType::HaltonOwen, ns, Draw::FirstPair)},
      {"sobol-owen", rmse_curve<SobolOwenSampler>(SamplerType::SobolOwen, ns, Draw::FirstPair)},
      {"sobol-owen film", rmse_curve<SobolOwenSampler>(SamplerType::SobolOwen, ns, Draw::Film)},
  };
  std::printf("RMSE over 64 seeds of the mean of exp(xy) (dims 2,3 via get2d; 'film' = dims 0,1)\n");
  std::printf("%-18s", "sampler");
  for (int n : ns) std::printf(" %9d", n);
  std::printf("   slope\n");
  std::vector<double> slopes;
  for (const Row& r : rows) {
    slopes.push_back(slope(ns, r.rmse));
    std::printf("%-18s", r.name);
    for (double e : r.rmse) std::printf(" %9.2e", e);
    std::printf("  %6.2f\n", slopes.back());
  }
  const auto at1024 = [&](int i) { return rows[size_t(i)].rmse.back(); };
  EXPECT_GT(slopes[0], -0.7);  // plain Monte Carlo: -1/2
  EXPECT_LT(slopes[0], -0.3);
  EXPECT_LT(slopes[4], -1.2);  // scrambled Sobol: ~ -3/2 on smooth integrands
  EXPECT_LT(slopes[5], -1.2);
  EXPECT_LT(slopes[4], slopes[0] - 0.6);
  EXPECT_LT(slopes[2], -0.9);  // Owen-scrambled Halton: ~ -1 (N not a power of its bases)
  EXPECT_LT(at1024(4), at1024(0) / 20);
  EXPECT_LT(at1024(2), at1024(0) / 10);
  // Fast and exact Owen Halton: the same accuracy (within the 64-seed noise).
  EXPECT_LT(at1024(2), 1.5 * at1024(3));
  EXPECT_LT(at1024(3), 1.5 * at1024(2));
}

}  // namespace
}  // namespace tessera
