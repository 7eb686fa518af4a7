#include "sphereguard/spheres/sphere_index.hpp"

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "support/brute_force.hpp"

namespace sphereguard {
namespace {

// Every centre lies in exactly one leaf, every node's box holds the centres below it.
void check_tree(const SphereIndex& index) {
  const auto& nodes = index.nodes();
  const SphereSet& s = index.spheres();
  std::vector<int> seen(s.size(), 0);
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const auto& node = nodes[n];
    if (node.count == 0) {
      ASSERT_LT(node.first, nodes.size());
      ASSERT_LT(n + 1, nodes.size());
      for (const std::size_t child : {n + 1, static_cast<std::size_t>(node.first)}) {
        for (int k = 0; k < 3; ++k) {
          EXPECT_LE(node.lo[k], nodes[child].lo[k]);
          EXPECT_GE(node.hi[k], nodes[child].hi[k]);
        }
      }
      continue;
    }
    ASSERT_LE(node.count, SphereIndex::kLeafSize);
    for (std::uint32_t j = node.first; j < node.first + node.count; ++j) {
      ASSERT_LT(j, s.size());
      ++seen[j];
      const float c[3] = {s.x()[j], s.y()[j], s.z()[j]};
      for (int k = 0; k < 3; ++k) {
        EXPECT_LE(node.lo[k], c[k]);
        EXPECT_GE(node.hi[k], c[k]);
      }
    }
  }
  for (int count : seen) EXPECT_EQ(count, 1);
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
  for (std::size_t i = 0; i < set.size(); ++i) before.push_back({set.x()[i], set.y()[i], set.z()[i]});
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
