// Rays aimed exactly at the shared edges and vertices of a grid mesh: every
// ray crosses the surface once, so exactly one triangle must claim it (no
// miss, no double count), near the origin and far from it.
#include "support/stability_report.h"
#include "accel/triangle_intersect.h"

namespace tessera::stability {
namespace {

TEST(StabilitySharedEdges, ExactlyOneTriangleClaimsEachRay) {
  for (const vec3 offset : {vec3(0.0f), vec3(1e4f, 1e4f, 0.0f), vec3(-3e5f, 7e4f, 1e3f)}) {
    const SharedEdgeResult r = shared_edge_rays(offset);
    report(r.row());
    EXPECT_GT(r.rays, 30'000u);
    EXPECT_EQ(r.misses, 0u) << "offset " << offset.x;
    EXPECT_EQ(r.double_counts, 0u) << "offset " << offset.x;
    EXPECT_EQ(r.accel_misses, 0u) << "offset " << offset.x;
  }
}

// The tie rule on its own: a square split along its diagonal, rays straight
// down through points exactly on the diagonal and through its corners, from
// both sides, for both windings of the pair.
TEST(StabilitySharedEdges, DiagonalAndCornersOfASquare) {
  const vec3 a(0, 0, 0), b(1, 0, 0), c(1, 1, 0), d(0, 1, 0);
  for (bool flip : {false, true}) {
    // Triangles (a,b,c) and (a,c,d) share the diagonal a–c.
    const vec3 t0[3] = {a, flip ? c : b, flip ? b : c};
    const vec3 t1[3] = {a, flip ? d : c, flip ? c : d};
    for (float s : {0.0f, 0.125f, 0.5f, 0.75f, 1.0f}) {
      for (float dir : {-1.0f, 1.0f}) {
        const vec3 target(s, s, 0.0f);
        const WatertightRay wr(target - vec3(0, 0, dir), vec3(0, 0, dir));
        TriangleHit h;
        const int claims = int(intersect_triangle(wr, t0[0], t0[1], t0[2], kInfinity, h)) +
                           int(intersect_triangle(wr, t1[0], t1[1], t1[2], kInfinity, h));
        // Corners a and c lie on the square's boundary: one or no claim is
        // right there (the neighbours outside are missing); inside, exactly one.
        if (s > 0.0f && s < 1.0f) EXPECT_EQ(claims, 1) << "s " << s << " dir " << dir << " flip " << flip;
        else EXPECT_LE(claims, 1) << "s " << s << " dir " << dir << " flip " << flip;
      }
    }
  }
}

}  // namespace
}  // namespace tessera::stability
