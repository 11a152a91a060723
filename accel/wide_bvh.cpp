#include "accel/wide_bvh.h"

#include <stdexcept>

namespace tessera {
namespace {

template <int N>
class Collapser {
 public:
  Collapser(const Bvh& bvh, const WideLeafFn& make_leaf, uint32_t empty_ref, WideBvh<N>& out)
      : bvh_(bvh), make_leaf_(make_leaf), empty_ref_(empty_ref), out_(out) {}

  void run() {
    out_.nodes.reserve(bvh_.nodes.size() / (N - 1) + 1);
    out_.nodes.emplace_back();
    const BvhNode& root = bvh_.nodes[0];
    // A root leaf still gets an inner wide node above it: traversal always
    // starts with a node test.
    if (root.is_leaf()) {
      uint32_t kids[N] = {0};
      write(0, kids, 1, 1);
      out_.root_leaf = out_.nodes[0].child[0];
    } else {
      emit(0, 0, 1);
    }
  }

 private:
  /// Fills wide node `w` with the children of binary inner node `b`, opening
  /// the largest-area inner child until N children are gathered.
  void emit(uint32_t b, uint32_t w, uint32_t depth) {
    uint32_t kids[N];
    int n = 2;
    kids[0] = bvh_.nodes[b].left();
    kids[1] = bvh_.nodes[b].right();
    while (n < N) {
      int best = -1;
      float best_area = -1.0f;
      for (int i = 0; i < n; ++i) {
        const BvhNode& c = bvh_.nodes[kids[i]];
        if (c.is_leaf()) continue;
        const float a = AABB{c.lo, c.hi}.half_area();
        if (a > best_area) {
          best_area = a;
          best = i;
        }
      }
      if (best < 0) break;
      const BvhNode& c = bvh_.nodes[kids[best]];
      kids[best] = c.left();
      kids[n++] = c.right();
    }
    write(w, kids, n, depth);
  }

  void write(uint32_t w, const uint32_t* kids, int n, uint32_t depth) {
    out_.depth = std::max(out_.depth, depth);
    uint32_t refs[N];
    for (int i = 0; i < N; ++i) {
      WideNode<N>& node = out_.nodes[w];
      for (int a = 0; a < 3; ++a) {
        node.bounds[2 * a][i] = kInfinity;
        node.bounds[2 * a + 1][i] = -kInfinity;
      }
      node.child[i] = empty_ref_;
    }
    for (int i = 0; i < n; ++i) {
      const BvhNode& c = bvh_.nodes[kids[i]];
      WideNode<N>& node = out_.nodes[w];
      for (int a = 0; a < 3; ++a) {
        node.bounds[2 * a][i] = c.lo[a];
        node.bounds[2 * a + 1][i] = c.hi[a];
      }
      if (c.is_leaf()) {
        refs[i] = make_leaf_(c.first(), c.count());
        ++out_.leaves;
      } else {
        refs[i] = uint32_t(out_.nodes.size());
        if (refs[i] >= WideRef::kLeafBit) throw std::length_error("wide BVH: too many nodes");
        out_.nodes.emplace_back();
      }
      out_.nodes[w].child[i] = refs[i];
    }
    for (int i = 0; i < n; ++i)
      if (!WideRef::is_leaf(refs[i])) emit(kids[i], refs[i], depth + 1);
  }

  const Bvh& bvh_;
  const WideLeafFn& make_leaf_;
  const uint32_t empty_ref_;
  WideBvh<N>& out_;
};

}  // namespace

template <int N>
WideBvh<N> collapse_bvh(const Bvh& bvh, const WideLeafFn& make_leaf, uint32_t empty_ref) {
  WideBvh<N> out;
  if (bvh.nodes.empty()) return out;
  Collapser<N>(bvh, make_leaf, empty_ref, out).run();
  return out;
}

template WideBvh<4> collapse_bvh<4>(const Bvh&, const WideLeafFn&, uint32_t);
template WideBvh<8> collapse_bvh<8>(const Bvh&, const WideLeafFn&, uint32_t);

}  // namespace tessera
