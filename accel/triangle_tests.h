#pragma once
/// The triangle test of the wide BLASes as a policy: WatertightTest, exact
/// on shared edges. (The traversal benchmark swaps in lab/moller_test.h's
/// Möller–Trumbore to measure what watertightness costs.)
#include "accel/triangle_packet.h"

namespace tessera {

struct WatertightTest {
  static constexpr const char* name = "watertight";
  template <class Isa>
  using RayData = PacketRay<Isa>;
  template <class Isa>
  static RayData<Isa> make(const vec3& o, const vec3& d) {
    return PacketRay<Isa>(WatertightRay(o, d));
  }
  template <class Isa, class LaneFilter>
  static bool closest(const RayData<Isa>& r, const TrianglePacket& p, float tmax, PacketHit& h,
                      const LaneFilter& accept) {
    return intersect_packet<Isa>(r, p, tmax, h, accept);
  }
  template <class Isa, class LaneFilter>
  static bool any(const RayData<Isa>& r, const TrianglePacket& p, float tmax, const LaneFilter& accept) {
    return occluded_packet<Isa>(r, p, tmax, accept);
  }
};

}  // namespace tessera
