#include "sphereguard/spheres/sphere_index.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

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

// The reference median splits (an independent copy of the rule over an index array): the range is
// split along the longest axis of its centres' bounds at the largest power of two of leaves (of
// blocks within a leaf) below its count. `half_split`: at the middle instead (negative control).
void reference_order(const SphereSet& s, std::uint32_t* first, std::uint32_t* last,
                     bool half_split = false) {
  const auto n = static_cast<std::size_t>(last - first);
  if (n <= 8) return;
  const float* axes[3] = {s.x(), s.y(), s.z()};
  float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (const std::uint32_t* i = first; i != last; ++i) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], axes[k][*i]);
      hi[k] = std::max(hi[k], axes[k][*i]);
    }
  }
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
  }
  const std::size_t unit = n <= SphereIndex::kLeafSize ? 8 : SphereIndex::kLeafSize;
  const std::size_t units = (n + unit - 1) / unit;
  std::size_t left = 1;
  while (2 * left < units) left *= 2;
  std::uint32_t* middle = half_split ? first + n / 2 : first + left * unit;
  const float* key = axes[axis];
  std::nth_element(first, middle, last,
                   [key](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  reference_order(s, first, middle, half_split);
  reference_order(s, middle, last, half_split);
}

// Per child of every node, its box, the exact bounds of the centres of its leaves and those of all
// but the last centre (a negative control: one centre left out).
struct ChildBounds {
  float box[6], exact[6], but_last[6];
};
std::vector<ChildBounds> child_bounds(const SphereIndex& index) {
  const auto& nodes = index.nodes();
  const SphereSet& s = index.spheres();
  const float* axes[3] = {s.x(), s.y(), s.z()};
  // The leaves below a child: the first and last leaf reached from it.
  struct Span {
    std::uint32_t first, last;
  };
  const auto span_of = [&](std::int32_t child, const auto& self) -> Span {
    if (child < 0) {
      const auto leaf = static_cast<std::uint32_t>(-(child + 1));
      return {leaf, leaf};
    }
    const auto& node = nodes[static_cast<std::size_t>(child)];
    Span out{UINT32_MAX, 0};
    for (int k = 0; k < SphereIndex::kWidth; ++k) {
      if (node.child[k] == SphereIndex::kNoChild) continue;
      const Span sub = self(node.child[k], self);
      out = {std::min(out.first, sub.first), std::max(out.last, sub.last)};
    }
    return out;
  };
  std::vector<ChildBounds> out;
  for (const auto& node : nodes) {
    for (int k = 0; k < SphereIndex::kWidth; ++k) {
      if (node.child[k] == SphereIndex::kNoChild) continue;
      const Span span = span_of(node.child[k], span_of);
      ChildBounds b{
          {node.lo_x[k], node.lo_y[k], node.lo_z[k], node.hi_x[k], node.hi_y[k], node.hi_z[k]},
          {INFINITY, INFINITY, INFINITY, -INFINITY, -INFINITY, -INFINITY},
          {INFINITY, INFINITY, INFINITY, -INFINITY, -INFINITY, -INFINITY}};
      const std::uint32_t end = index.leaf_end(span.last);
      for (std::uint32_t j = index.leaf_first(span.first); j < end; ++j) {
        for (int a = 0; a < 3; ++a) {
          b.exact[a] = std::min(b.exact[a], axes[a][j]);
          b.exact[3 + a] = std::max(b.exact[3 + a], axes[a][j]);
          if (j + 1 == end) continue;
          b.but_last[a] = std::min(b.but_last[a], axes[a][j]);
          b.but_last[3 + a] = std::max(b.but_last[3 + a], axes[a][j]);
        }
      }
      out.push_back(b);
    }
  }
  return out;
}

TEST(SphereIndex, OrderIsTheReferenceMedianSplit) {
  std::mt19937 rng(19);
  // 70001 spheres: the top splits run on two threads (from 2^16 spheres).
  for (const std::size_t n : {9u, 100u, 5003u, 70001u}) {
    const SphereSet set = testing::random_cube_set(rng, n, 0.02, 2.0);
    std::vector<std::uint32_t> order;
    const SphereIndex index(set, {}, &order);
    std::vector<std::uint32_t> expected(n), wrong(n);
    std::iota(expected.begin(), expected.end(), 0u);
    wrong = expected;
    reference_order(set, expected.data(), expected.data() + n);
    EXPECT_EQ(order, expected) << n;
    // Negative control: the split at the middle gives another order, which the check would see.
    reference_order(set, wrong.data(), wrong.data() + n, true);
    if (n > 100) {
      EXPECT_NE(order, wrong) << n;
    }
  }
}

TEST(SphereIndex, ChildBoxesAreTheExactBoundsOfTheirCentres) {
  std::mt19937 rng(23);
  for (const std::size_t n : {17u, 1000u, 70001u}) {
    const SphereIndex index(testing::random_plane_set(rng, n, 0.02));
    EXPECT_EQ(index.nodes().capacity(), index.nodes().size());  // reserved exactly
    int missed = 0;  // children whose box the bounds without their last centre would not match
    for (const ChildBounds& b : child_bounds(index)) {
      for (int a = 0; a < 6; ++a) EXPECT_EQ(b.box[a], b.exact[a]) << n;
      if (!std::equal(b.box, b.box + 6, b.but_last)) ++missed;
    }
    EXPECT_GT(missed, 0);
  }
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
