#include "sphereguard/spheres/sphere_index.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "support/brute_force.hpp"

namespace sphereguard {
namespace {

// Every centre lies in exactly one leaf; every child box holds the centres below it.
void check_tree(const SphereIndex& index) {
  const auto& nodes = index.nodes();
  const SphereSet& s = index.spheres();
  std::vector<int> seen(s.size(), 0);
  std::vector<int> reached(nodes.size(), 0);
  // Walk from the root, checking each child's box against everything below it.
  struct Item {
    std::int32_t child;
    float lo[3], hi[3];
  };
  std::vector<Item> todo = {{0, {-INFINITY, -INFINITY, -INFINITY}, {INFINITY, INFINITY, INFINITY}}};
  while (!todo.empty()) {
    const Item item = todo.back();
    todo.pop_back();
    if (item.child < 0) {
      const auto leaf = static_cast<std::uint32_t>(-(item.child + 1));
      ASSERT_LE(index.leaf_end(leaf) - index.leaf_first(leaf), SphereIndex::kLeafSize);
      for (std::uint32_t j = index.leaf_first(leaf); j < index.leaf_end(leaf); ++j) {
        ++seen[j];
        const float c[3] = {s.x()[j], s.y()[j], s.z()[j]};
        for (int k = 0; k < 3; ++k) {
          EXPECT_LE(item.lo[k], c[k]);
          EXPECT_GE(item.hi[k], c[k]);
        }
      }
      continue;
    }
    ASSERT_LT(static_cast<std::size_t>(item.child), nodes.size());
    ++reached[static_cast<std::size_t>(item.child)];
    const auto& node = nodes[static_cast<std::size_t>(item.child)];
    for (int k = 0; k < SphereIndex::kWidth; ++k) {
      if (node.child[k] == SphereIndex::kNoChild) {
        EXPECT_GT(node.lo_x[k], node.hi_x[k]);  // an empty box
        continue;
      }
      Item next{node.child[k],
                {node.lo_x[k], node.lo_y[k], node.lo_z[k]},
                {node.hi_x[k], node.hi_y[k], node.hi_z[k]}};
      for (int a = 0; a < 3; ++a) {  // nested inside the parent's box
        EXPECT_LE(item.lo[a], next.lo[a]);
        EXPECT_GE(item.hi[a], next.hi[a]);
      }
      todo.push_back(next);
    }
  }
  for (int count : seen) EXPECT_EQ(count, 1);
  for (int count : reached) EXPECT_EQ(count, 1);
}

TEST(SphereIndex, EmptySetHasNoNodes) {
  SphereIndex index(SphereSet(0.02));
  EXPECT_TRUE(index.empty());
  EXPECT_TRUE(index.nodes().empty());
}

TEST(SphereIndex, TreeCoversEverySphereOnce) {
  std::mt19937 rng(7);
  for (const std::size_t n : {1u, 15u, 16u, 17u, 1000u, 5003u}) {
    SphereIndex index(testing::random_cube_set(rng, n, 0.02, 2.0));
    EXPECT_EQ(index.spheres().size(), n);
    check_tree(index);
  }
}

TEST(SphereIndex, ReorderingKeepsTheSameCentres) {
  std::mt19937 rng(3);
  SphereSet set = testing::random_plane_set(rng, 2000, 0.02);
  std::vector<std::array<float, 3>> before, after;
  for (std::size_t i = 0; i < set.size(); ++i)
    before.push_back({set.x()[i], set.y()[i], set.z()[i]});
  SphereIndex index(set);
  const SphereSet& s = index.spheres();
  for (std::size_t i = 0; i < s.size(); ++i) after.push_back({s.x()[i], s.y()[i], s.z()[i]});
  std::sort(before.begin(), before.end());
  std::sort(after.begin(), after.end());
  EXPECT_EQ(before, after);
}

TEST(SphereIndex, CoincidentCentres) {
  SphereSet set(0.02);
  for (int i = 0; i < 100; ++i) set.add(Vec3(0.5, 0.5, 0.5));
  SphereIndex index(set);
  check_tree(index);
}

TEST(SphereIndex, IndexMemoryIsSmall) {
  std::mt19937 rng(11);
  SphereIndex index(testing::random_plane_set(rng, 100000, 0.02));
  EXPECT_LE(static_cast<double>(index.memory_bytes()) / index.spheres().size(), 8.0);
  EXPECT_LE(static_cast<double>(index.spheres().memory_bytes()) / index.spheres().size(), 16.0);
}

}  // namespace
}  // namespace sphereguard
