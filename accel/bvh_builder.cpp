#include "accel/bvh_builder.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_group.h>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <atomic>
#include <bit>
#include <memory>

namespace tessera {
namespace {

// Four-lane float vectors (GCC/Clang vector extension: SSE on x86, NEON on
// ARM, plain code elsewhere). Lane 3 is unused by the geometry.
using v4f = float __attribute__((vector_size(16)));
using v4i = int32_t __attribute__((vector_size(16)));

#if defined(__SSE2__)
inline v4f vmin(v4f a, v4f b) { return (v4f)_mm_min_ps((__m128)a, (__m128)b); }
inline v4f vmax(v4f a, v4f b) { return (v4f)_mm_max_ps((__m128)a, (__m128)b); }
#else
inline v4f vmin(v4f a, v4f b) { return a < b ? a : b; }
inline v4f vmax(v4f a, v4f b) { return a > b ? a : b; }
#endif

/// No default member initialisers: the bin arrays must not construct every
/// box on creation (Box::empty() makes an empty one).
struct Box {
  v4f lo, hi;
  static Box empty() {
    Box b;
    b.lo = v4f{kInfinity, kInfinity, kInfinity, 0.0f};
    b.hi = v4f{-kInfinity, -kInfinity, -kInfinity, 0.0f};
    return b;
  }
  void extend(v4f l, v4f h) {
    lo = vmin(lo, l);
    hi = vmax(hi, h);
  }
  void extend(v4f p) { extend(p, p); }
  void extend(const Box& b) { extend(b.lo, b.hi); }
  [[nodiscard]] float half_area() const {
    const v4f e = vmax(hi - lo, v4f{0, 0, 0, 0});
    return e[0] * e[1] + e[1] * e[2] + e[2] * e[0];
  }
};

/// A primitive's box with its index in lane 3 of `lo_id` (as raw bits), so
/// partitioning moves one 32-byte record. lo() masks the index away: it would
/// be a denormal, and denormal arithmetic is a microcode slow path.
struct PrimRef {
  v4f lo_id;
  v4f hi;
  [[nodiscard]] v4f lo() const { return (v4f)((v4i)lo_id & v4i{-1, -1, -1, 0}); }
  [[nodiscard]] uint32_t id() const { return std::bit_cast<uint32_t>(lo_id[3]); }
  [[nodiscard]] v4f centroid2() const { return lo() + hi; }  ///< twice the centre
};
static_assert(sizeof(PrimRef) == 32);

constexpr int kMaxBins = 32;
/// Subtrees at least this big are built as separate TBB tasks.
constexpr uint32_t kTaskThreshold = 4096;
/// Nodes at least this big bin their primitives in parallel.
constexpr uint32_t kParallelBinThreshold = 32768;
/// Past this depth the builder splits at the object median, which halves the
/// count each level: depth stays below kBvhStackSize for any count < 2^31.
constexpr uint32_t kMedianSplitDepth = kBvhStackSize / 2;

/// Per-axis bins; only the first `n` of each axis are initialised and used.
struct Bins {
  Box box[3][kMaxBins];
  uint32_t count[3][kMaxBins];
  explicit Bins(int n) {
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i < n; ++i) {
        box[a][i] = Box::empty();
        count[a][i] = 0;
      }
  }
  void merge(const Bins& o, int n) {
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i < n; ++i) {
        box[a][i].extend(o.box[a][i]);
        count[a][i] += o.count[a][i];
      }
  }
};

/// Bin index of a (doubled) centroid per axis; the same arithmetic decides
/// the partition, so bins and partition always agree.
struct Binner {
  v4f origin;  // doubled-centroid bounds' lower corner
  v4f scale;   // bins / extent, 0 on axes without extent
  int bins;
  [[nodiscard]] v4i index(v4f c2) const {
#if defined(__SSE4_1__)
    const __m128i i = _mm_cvttps_epi32((__m128)((c2 - origin) * scale));
    return (v4i)_mm_min_epi32(_mm_max_epi32(i, _mm_setzero_si128()), _mm_set1_epi32(bins - 1));
#else
    v4i i = __builtin_convertvector((c2 - origin) * scale, v4i);
    i = i < 0 ? 0 : i;
    return i > bins - 1 ? bins - 1 : i;
#endif
  }
  /// The same arithmetic on one axis (the partition's test).
  [[nodiscard]] int index(v4f c2, int axis) const {
    const int i = int((c2[axis] - origin[axis]) * scale[axis]);
    return std::clamp(i, 0, bins - 1);
  }
};

struct Split {
  int axis = -1;
  int bin = -1;
  float cost = kInfinity;
};

class Builder {
 public:
  Builder(std::span<const AABB> bounds, const BvhBuildOptions& opt, Bvh& out)
      : opt_(opt), bins_(std::clamp(opt.bins, 2, kMaxBins)), out_(out) {
    // Leaf blocks are a power of two, so a leaf's cost is a shift.
    while ((2u << block_shift_) <= uint32_t(std::max(1, opt.leaf_block))) ++block_shift_;
    block_mask_ = (1u << block_shift_) - 1;
    const uint32_t n = uint32_t(bounds.size());
    refs_.resize(n);
    for (uint32_t i = 0; i < n; ++i) {
      const AABB& b = bounds[i];
      refs_[i].lo_id = v4f{b.lo.x, b.lo.y, b.lo.z, std::bit_cast<float>(i)};
      refs_[i].hi = v4f{b.hi.x, b.hi.y, b.hi.z, 0.0f};
    }
    nodes_.reset(new BvhNode[size_t(2) * n]);  // a binary tree over n leaves has < 2n nodes
  }

  void run() {
    const uint32_t n = uint32_t(refs_.size());
    Box bounds = Box::empty(), cbounds = Box::empty();
    for (const PrimRef& r : refs_) {
      bounds.extend(r.lo(), r.hi);
      cbounds.extend(r.centroid2());
    }
    build(0, 0, n, bounds, cbounds, 1);
    finish();
  }

 private:
  [[nodiscard]] float leaf_cost(uint32_t n) const { return float((n + block_mask_) >> block_shift_); }

  void make_leaf(uint32_t node, uint32_t begin, uint32_t count, const Box& b) {
    BvhNode& nd = nodes_[node];
    nd.lo = vec3(b.lo[0], b.lo[1], b.lo[2]);
    nd.hi = vec3(b.hi[0], b.hi[1], b.hi[2]);
    nd.a = begin;
    nd.b = BvhNode::kLeafBit | count;
  }

  void bin_range(Bins& bins, const Binner& binner, uint32_t begin, uint32_t end) const {
    for (uint32_t i = begin; i < end; ++i) {
      const PrimRef& r = refs_[i];
      const v4f lo = r.lo();
      const v4i idx = binner.index(lo + r.hi);
      for (int a = 0; a < 3; ++a) {
        bins.box[a][idx[a]].extend(lo, r.hi);
        bins.count[a][idx[a]]++;
      }
    }
  }

  [[nodiscard]] Split find_split(const Bins& bins, v4f cext, int nbins) const {
    Split best;
    float rcost[kMaxBins];  // suffix: leaf cost × half area of bins [i, bins)
    for (int a = 0; a < 3; ++a) {
      if (!(cext[a] > 0.0f)) continue;
      Box acc = Box::empty();
      uint32_t rc = 0;
      for (int i = nbins - 1; i > 0; --i) {
        acc.extend(bins.box[a][i]);
        rc += bins.count[a][i];
        rcost[i] = rc ? leaf_cost(rc) * acc.half_area() : kInfinity;
      }
      Box left = Box::empty();
      uint32_t lc = 0;
      for (int i = 0; i < nbins - 1; ++i) {
        left.extend(bins.box[a][i]);
        lc += bins.count[a][i];
        if (lc == 0) continue;
        const float cost = leaf_cost(lc) * left.half_area() + rcost[i + 1];
        if (cost < best.cost) best = {a, i, cost};
      }
    }
    return best;
  }

  /// Hoare partition by bin, accumulating each side's bounds on the way.
  uint32_t partition(uint32_t begin, uint32_t end, const Binner& binner, const Split& s, Box b[2], Box cb[2]) {
    uint32_t i = begin, j = end;
    for (;;) {
      while (i < j) {
        const v4f c = refs_[i].centroid2();
        if (binner.index(c, s.axis) > s.bin) break;
        b[0].extend(refs_[i].lo(), refs_[i].hi);
        cb[0].extend(c);
        ++i;
      }
      while (i < j) {
        const v4f c = refs_[j - 1].centroid2();
        if (binner.index(c, s.axis) <= s.bin) break;
        b[1].extend(refs_[j - 1].lo(), refs_[j - 1].hi);
        cb[1].extend(c);
        --j;
      }
      if (i >= j) return i;
      std::swap(refs_[i], refs_[j - 1]);
    }
  }

  void bounds_of(uint32_t begin, uint32_t end, Box& b, Box& cb) const {
    for (uint32_t i = begin; i < end; ++i) {
      b.extend(refs_[i].lo(), refs_[i].hi);
      cb.extend(refs_[i].centroid2());
    }
  }

  void build(uint32_t node, uint32_t begin, uint32_t end, const Box& bounds, const Box& cbounds, uint32_t depth) {
    uint32_t seen = max_depth_.load(std::memory_order_relaxed);
    while (seen < depth && !max_depth_.compare_exchange_weak(seen, depth, std::memory_order_relaxed)) {
    }
    const uint32_t count = end - begin;
    // Up to one block per leaf no split can pay: it costs at least the
    // traversal step (1) on top, and the leaf costs 1.
    const bool fits = count <= uint32_t(std::max(1, opt_.max_leaf_size));
    if (count == 1 || (fits && leaf_cost(count) <= 1.0f && opt_.traversal_cost >= 1.0f))
      return make_leaf(node, begin, count, bounds);

    const v4f cext = cbounds.hi - cbounds.lo;
    Split split;
    // A small node needs no more bins than primitives: the per-node cost of
    // clearing and sweeping the bins dominates the build's lower levels.
    const int nbins = int(std::min<uint32_t>(uint32_t(bins_), std::max<uint32_t>(2, count)));
    Binner binner{cbounds.lo, v4f{0, 0, 0, 0}, nbins};
    if (depth < kMedianSplitDepth) {
      for (int a = 0; a < 3; ++a) binner.scale[a] = cext[a] > 0.0f ? float(nbins) / cext[a] : 0.0f;
      Bins bins(nbins);
      if (count >= kParallelBinThreshold) {
        bins = tbb::parallel_reduce(
            tbb::blocked_range<uint32_t>(begin, end, 8192), Bins(nbins),
            [&](const tbb::blocked_range<uint32_t>& r, Bins acc) {
              bin_range(acc, binner, r.begin(), r.end());
              return acc;
            },
            [&](Bins x, const Bins& y) {
              x.merge(y, nbins);
              return x;
            });
      } else {
        bin_range(bins, binner, begin, end);
      }
      split = find_split(bins, cext, nbins);
    }

    const float parent_area = bounds.half_area();
    const float split_cost = parent_area > 0.0f ? opt_.traversal_cost + split.cost / parent_area : kInfinity;
    if (fits && (split.axis < 0 || split_cost >= leaf_cost(count))) return make_leaf(node, begin, count, bounds);

    Box cb[2] = {Box::empty(), Box::empty()}, cc[2] = {Box::empty(), Box::empty()};
    uint32_t mid = begin;
    if (split.axis >= 0) mid = partition(begin, end, binner, split, cb, cc);
    if (split.axis < 0 || mid == begin || mid == end) {
      // All centroids coincide, or the tree is deep: object median on the widest axis.
      const int axis = cext[0] > cext[1] ? (cext[0] > cext[2] ? 0 : 2) : (cext[1] > cext[2] ? 1 : 2);
      mid = begin + count / 2;
      std::nth_element(refs_.begin() + begin, refs_.begin() + mid, refs_.begin() + end,
                       [axis](const PrimRef& x, const PrimRef& y) { return x.centroid2()[axis] < y.centroid2()[axis]; });
      cb[0] = cb[1] = cc[0] = cc[1] = Box::empty();
      bounds_of(begin, mid, cb[0], cc[0]);
      bounds_of(mid, end, cb[1], cc[1]);
    }

    const uint32_t left = next_.fetch_add(2, std::memory_order_relaxed);
    BvhNode& nd = nodes_[node];
    nd.lo = vec3(bounds.lo[0], bounds.lo[1], bounds.lo[2]);
    nd.hi = vec3(bounds.hi[0], bounds.hi[1], bounds.hi[2]);
    nd.a = left;
    nd.b = left + 1;
    if (count >= kTaskThreshold) {
      tbb::task_group g;
      g.run([&] { build(left, begin, mid, cb[0], cc[0], depth + 1); });
      build(left + 1, mid, end, cb[1], cc[1], depth + 1);
      g.wait();
    } else {
      build(left, begin, mid, cb[0], cc[0], depth + 1);
      build(left + 1, mid, end, cb[1], cc[1], depth + 1);
    }
  }

  /// Renumbers the nodes in depth-first order with sibling pairs adjacent, so
  /// the layout does not depend on which task allocated first.
  void finish() {
    out_.max_depth = max_depth_.load();
    out_.nodes.resize(next_.load());
    out_.nodes[0] = nodes_[0];
    struct Item {
      uint32_t src, dst;
    };
    std::vector<Item> stack{{0, 0}};
    uint32_t next = 1;
    while (!stack.empty()) {
      const Item it = stack.back();
      stack.pop_back();
      const BvhNode& s = nodes_[it.src];
      BvhNode& d = out_.nodes[it.dst];
      d = s;
      if (s.is_leaf()) continue;
      d.a = next;
      d.b = next + 1;
      next += 2;
      stack.push_back({s.b, d.b});
      stack.push_back({s.a, d.a});
    }
    out_.prim_order.resize(refs_.size());
    for (size_t i = 0; i < refs_.size(); ++i) out_.prim_order[i] = refs_[i].id();
  }

  const BvhBuildOptions& opt_;
  const int bins_;
  uint32_t block_shift_ = 0, block_mask_ = 0;
  Bvh& out_;
  std::vector<PrimRef> refs_;
  std::unique_ptr<BvhNode[]> nodes_;  // not zeroed: every used node is written
  std::atomic<uint32_t> next_{1};
  std::atomic<uint32_t> max_depth_{0};
};

}  // namespace

Bvh build_bvh(std::span<const AABB> prim_bounds, const BvhBuildOptions& opt) {
  Bvh bvh;
  if (prim_bounds.empty()) return bvh;
  Builder(prim_bounds, opt, bvh).run();
  return bvh;
}

}  // namespace tessera
