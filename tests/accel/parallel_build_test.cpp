// The binned SAH build runs as TBB tasks; its result must not depend on the
// thread count (same nodes, same order, same primitive order).
#include "accel/bvh_builder.h"
#include "io/gltf_loader.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cstring>

namespace tessera {
namespace {

std::vector<AABB> bunny_boxes() {
  const Scene s = load_gltf_file(test::source_path("scenes/cornell-bunny.gltf"));
  const Mesh* m = &s.meshes[0];
  for (const Mesh& x : s.meshes)
    if (x.triangle_count() > m->triangle_count()) m = &x;
  std::vector<AABB> boxes;
  for (const uvec3& t : m->triangles) {
    AABB b;
    b.extend(m->positions[t.x]);
    b.extend(m->positions[t.y]);
    b.extend(m->positions[t.z]);
    boxes.push_back(b);
  }
  return boxes;
}

void expect_identical(const Bvh& a, const Bvh& b) {
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  ASSERT_EQ(a.prim_order, b.prim_order);
  EXPECT_EQ(a.max_depth, b.max_depth);
  EXPECT_EQ(std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size() * sizeof(BvhNode)), 0);
}

TEST(ParallelBuild, SameTreeOnOneAndManyThreads) {
  const std::vector<AABB> boxes = bunny_boxes();
  for (int block : {1, 4}) {
    BvhBuildOptions opt;
    opt.leaf_block = block;
    Bvh one, many;
    tbb::task_arena(1).execute([&] { one = build_bvh(boxes, opt); });
    tbb::task_arena(4).execute([&] { many = build_bvh(boxes, opt); });
    expect_identical(one, many);
  }
}

TEST(ParallelBuild, TreeCoversEveryPrimitiveOnceWithinDepthBound) {
  const std::vector<AABB> boxes = bunny_boxes();
  BvhBuildOptions opt;
  opt.leaf_block = 4;
  const Bvh bvh = build_bvh(boxes, opt);
  std::vector<int> seen(boxes.size(), 0);
  size_t leaves = 0;
  for (const BvhNode& n : bvh.nodes) {
    if (!n.is_leaf()) {
      ASSERT_LT(n.left(), bvh.nodes.size());
      ASSERT_EQ(n.right(), n.left() + 1);  // sibling pairs stay adjacent
      continue;
    }
    ++leaves;
    EXPECT_LE(n.count(), uint32_t(opt.max_leaf_size));
    for (uint32_t i = n.first(); i < n.first() + n.count(); ++i) {
      const uint32_t p = bvh.prim_order[i];
      ++seen[p];
      // The leaf box contains its primitives.
      for (int a = 0; a < 3; ++a) {
        EXPECT_LE(n.lo[a], boxes[p].lo[a]);
        EXPECT_GE(n.hi[a], boxes[p].hi[a]);
      }
    }
  }
  for (int s : seen) ASSERT_EQ(s, 1);
  EXPECT_LT(bvh.max_depth, uint32_t(kBvhStackSize));
  // Blocks of four: leaves mostly hold three or four triangles.
  EXPECT_LT(double(leaves), 0.4 * double(boxes.size()));
}

TEST(ParallelBuild, DegenerateInputsTerminate) {
  // All boxes identical (no SAH split exists) and a long thin line of boxes.
  std::vector<AABB> same(1000, AABB{vec3(0), vec3(1)});
  const Bvh a = build_bvh(same);
  EXPECT_EQ(a.prim_order.size(), same.size());
  EXPECT_LT(a.max_depth, uint32_t(kBvhStackSize));
  std::vector<AABB> line;
  for (int i = 0; i < 5000; ++i) line.push_back(AABB{vec3(float(i) * 1e-3f, 0, 0), vec3(float(i) * 1e-3f, 0, 0)});
  const Bvh b = build_bvh(line);
  EXPECT_EQ(b.prim_order.size(), line.size());
  EXPECT_LT(b.max_depth, uint32_t(kBvhStackSize));
}

}  // namespace
}  // namespace tessera
