#include "sphereguard/spheres/sphere_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace sphereguard {

namespace {

// Splits order[first, last) at a multiple of the leaf size along the longest axis of its centres'
// bounds (a median split), recursively, so that leaves are compact patches of the surface.
void median_order(const SphereSet& s, std::uint32_t* first, std::uint32_t* last) {
  const std::size_t n = static_cast<std::size_t>(last - first);
  if (n <= SphereIndex::kLeafSize) return;
  float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  const float* axes[3] = {s.x(), s.y(), s.z()};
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
  // Left half: half of the leaves (rounded down), so every leaf but the last is full.
  const std::size_t leaves = (n + SphereIndex::kLeafSize - 1) / SphereIndex::kLeafSize;
  std::uint32_t* middle = first + (leaves / 2) * SphereIndex::kLeafSize;
  const float* key = axes[axis];
  std::nth_element(first, middle, last,
                   [key](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  median_order(s, first, middle);
  median_order(s, middle, last);
}

}  // namespace

SphereIndex::SphereIndex(SphereSet spheres) : spheres_(std::move(spheres)) {
  if (spheres_.empty()) return;
  std::vector<std::uint32_t> order(spheres_.size());
  std::iota(order.begin(), order.end(), 0u);
  median_order(spheres_, order.data(), order.data() + order.size());
  spheres_.permute(order);
  const auto leaves =
      static_cast<std::uint32_t>((spheres_.size() + kLeafSize - 1) / kLeafSize);
  nodes_.reserve(2 * static_cast<std::size_t>(leaves) - 1);
  build(0, leaves);
}

std::uint32_t SphereIndex::build(std::uint32_t first_leaf, std::uint32_t leaf_count) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back(Node{});
  Node node{};
  if (leaf_count == 1) {
    const std::uint32_t first = first_leaf * kLeafSize;
    const std::uint32_t last =
        std::min<std::uint32_t>(first + kLeafSize, static_cast<std::uint32_t>(spheres_.size()));
    const float* axes[3] = {spheres_.x(), spheres_.y(), spheres_.z()};
    for (int k = 0; k < 3; ++k) {
      node.lo[k] = *std::min_element(axes[k] + first, axes[k] + last);
      node.hi[k] = *std::max_element(axes[k] + first, axes[k] + last);
    }
    node.first = first;
    node.count = last - first;
  } else {
    const std::uint32_t left_count = leaf_count / 2;
    const std::uint32_t left = build(first_leaf, left_count);
    const std::uint32_t right = build(first_leaf + left_count, leaf_count - left_count);
    for (int k = 0; k < 3; ++k) {
      node.lo[k] = std::min(nodes_[left].lo[k], nodes_[right].lo[k]);
      node.hi[k] = std::max(nodes_[left].hi[k], nodes_[right].hi[k]);
    }
    node.first = right;
    node.count = 0;
  }
  nodes_[index] = node;
  return index;
}

}  // namespace sphereguard
