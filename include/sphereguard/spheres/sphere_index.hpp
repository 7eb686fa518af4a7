#pragma once
// Spatial index for equal-radius spheres: a bounding-volume hierarchy over their centres.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sphereguard/spheres/sphere_set.hpp"

namespace sphereguard {

/// BVH over the centres of an equal-radius sphere set. Owns the set, reordered by recursive median
/// splits so that each leaf is a compact run of at most kLeafSize spheres. Immutable once built.
class SphereIndex {
 public:
  static constexpr std::uint32_t kLeafSize = 16;

  /// Node: bounds of the centres below it (world frame, m). Leaf: spheres [first, first + count).
  /// Internal (count == 0): children are this node + 1 and node `first`.
  struct Node {
    float lo[3];
    float hi[3];
    std::uint32_t first;
    std::uint32_t count;
  };

  SphereIndex() = default;
  /// Reorders `spheres` by median splits along the longest axis and builds the tree; O(n log n).
  explicit SphereIndex(SphereSet spheres);

  /// The indexed spheres, in index order: witnesses and CSV rows use these positions.
  const SphereSet& spheres() const noexcept { return spheres_; }
  const std::vector<Node>& nodes() const noexcept { return nodes_; }
  bool empty() const noexcept { return spheres_.empty(); }
  double radius() const noexcept { return spheres_.radius(); }
  /// Bytes held by the hierarchy alone (the sphere set is counted by SphereSet::memory_bytes).
  std::size_t memory_bytes() const noexcept { return nodes_.capacity() * sizeof(Node); }

 private:
  std::uint32_t build(std::uint32_t first_leaf, std::uint32_t leaf_count);
  SphereSet spheres_;
  std::vector<Node> nodes_;
};

}  // namespace sphereguard
