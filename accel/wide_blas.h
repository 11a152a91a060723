#pragma once
/// Bottom-level structure for the wide layouts: an N-wide BVH over triangle
/// packets (four triangles in SoA form) stored in leaf order, so a leaf is a
/// contiguous run of packets. The original triangle index is kept beside the
/// packets and read once per ray, for the hit only. The traversal ISA is a
/// template parameter of the queries, so the tests can run every path on one
/// structure.
#include "accel/blas.h"
#include "scene/mesh.h"
#include "accel/surface_hit.h"
#include "accel/trace_counters.h"
#include "accel/triangle_packet.h"
#include "accel/triangle_tests.h"
#include "accel/wide_traversal.h"

#include <type_traits>
#include <vector>

namespace tessera {

/// Everything a wide query needs from one ray in one space, computed once:
/// the world-space ray serves the TLAS and every identity instance.
template <int N, class Isa, class Test = WatertightTest>
struct WideRay {
  using PI = PacketIsa<Isa>;
  NodeRay<N, Isa> node;
  typename Test::template RayData<PI> packet;
  WideRay(const vec3& o, const vec3& d, const vec3& inv_d)
      : node(o, inv_d, 0.0f), packet(Test::template make<PI>(o, d)) {}
};

/// Build parameters of the binary tree that the wide BVHs collapse (chosen by
/// measurement with `tessera bench traverse`).
struct WideBuildParams {
  int max_leaf_size = 8;
  float traversal_cost = 1.0f;
};

template <int N>
class WideBlas {
 public:
  WideBlas() = default;
  explicit WideBlas(const Mesh& mesh, const WideBuildParams& params = {});

  /// Closest hit in object space; `tmax` shrinks on a hit.
  /// `accept(prim, hit)` is blas.h's hit filter, asked per lane hit before
  /// it is committed (AcceptAllHits compiles to nothing).
  template <class Isa = BestIsa<N>, class Test = WatertightTest, class HitFilter = AcceptAllHits>
  bool intersect(const WideRay<N, Isa, Test>& r, float& tmax, SurfaceHit& hit, TraceCounters& c,
                 const HitFilter& accept = {}) const {
    using PI = PacketIsa<Isa>;
    uint32_t slot = 0;
    float b1 = 0.0f, b2 = 0.0f;
    auto leaf = [&](uint32_t first, uint32_t count, float& tm) {
      bool any = false;
      c.triangle_tests += TrianglePacket::kLanes * count;
      for (uint32_t k = first; k < first + count; ++k) {
        PacketHit ph;
        if (Test::template closest<PI>(r.packet, packets_[k], tm, ph, lane_filter(k, accept))) {
          tm = ph.t;
          slot = k * TrianglePacket::kLanes + uint32_t(ph.lane);
          b1 = ph.b1;
          b2 = ph.b2;
          any = true;
        }
      }
      return any;
    };
    bool found;
    if (bvh_.root_leaf) {
      found = leaf(WideRef::first(bvh_.root_leaf), WideRef::count(bvh_.root_leaf), tmax);
    } else {
      TraversalCounters tc;
      found = wide_closest<N, Isa>(bvh_, r.node, tmax, tc, leaf);
      c.box_tests += tc.box_tests;
    }
    if (found) {
      hit.t = tmax;
      hit.b1 = b1;
      hit.b2 = b2;
      hit.prim = prims_[slot];
    }
    return found;
  }

  /// Any hit in (0, tmax).
  template <class Isa = BestIsa<N>, class Test = WatertightTest, class HitFilter = AcceptAllHits>
  bool occluded(const WideRay<N, Isa, Test>& r, float tmax, TraceCounters& c, const HitFilter& accept = {}) const {
    using PI = PacketIsa<Isa>;
    auto leaf = [&](uint32_t first, uint32_t count) {
      for (uint32_t k = first; k < first + count; ++k) {
        c.triangle_tests += TrianglePacket::kLanes;
        if (Test::template any<PI>(r.packet, packets_[k], tmax, lane_filter(k, accept))) return true;
      }
      return false;
    };
    if (bvh_.root_leaf) return leaf(WideRef::first(bvh_.root_leaf), WideRef::count(bvh_.root_leaf));
    TraversalCounters tc;
    const bool found = wide_any<N, Isa>(bvh_, r.node, tmax, tc, leaf);
    c.box_tests += tc.box_tests;
    return found;
  }

  template <class Isa = BestIsa<N>>
  bool intersect(const vec3& o, const vec3& d, const vec3& inv_d, float& tmax, SurfaceHit& hit,
                 TraceCounters& c) const {
    return intersect<Isa>(WideRay<N, Isa>(o, d, inv_d), tmax, hit, c);
  }
  template <class Isa = BestIsa<N>>
  bool occluded(const vec3& o, const vec3& d, const vec3& inv_d, float tmax, TraceCounters& c) const {
    return occluded<Isa>(WideRay<N, Isa>(o, d, inv_d), tmax, c);
  }

  [[nodiscard]] const AABB& bounds() const { return bounds_; }
  [[nodiscard]] const WideBvh<N>& bvh() const { return bvh_; }
  [[nodiscard]] size_t packet_count() const { return packets_.size(); }
  [[nodiscard]] size_t memory_bytes() const {
    return bvh_.memory_bytes() + packets_.size() * (sizeof(TrianglePacket) + TrianglePacket::kLanes * sizeof(uint32_t));
  }

 private:
  /// The packet's lane filter for a BLAS hit filter: lane → mesh triangle.
  template <class HitFilter>
  auto lane_filter(uint32_t packet, const HitFilter& accept) const {
    if constexpr (std::is_same_v<HitFilter, AcceptAllHits>) {
      return AcceptAllLanes{};
    } else {
      return [this, packet, &accept](int lane, const TriangleHit& th) {
        return accept(prims_[packet * TrianglePacket::kLanes + uint32_t(lane)], th);
      };
    }
  }

  WideBvh<N> bvh_;
  /// Leaf order; packets_[0] is all NaN, the leaf of every unused child slot.
  std::vector<TrianglePacket> packets_;
  std::vector<uint32_t> prims_;  ///< mesh triangle index per packet lane
  AABB bounds_;
};

extern template class WideBlas<4>;
extern template class WideBlas<8>;

}  // namespace tessera
