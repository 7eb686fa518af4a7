#pragma once
// Spatial index for equal-radius spheres: an 8-wide bounding-volume hierarchy over their centres.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "sphereguard/spheres/candidate_grid.hpp"
#include "sphereguard/spheres/sphere_set.hpp"

namespace sphereguard {

/// 8-wide BVH over the centres of an equal-radius sphere set. Owns the set, reordered by recursive
/// median splits along the longest axis, so that each leaf is a compact run of at most kLeafSize
/// consecutive spheres (each half of a leaf, an 8-sphere block, is a median split too). A node
/// holds the boxes of up to 8 children in SoA form, so one SIMD step tests a query against all of
/// them. A CandidateGrid over the space near the set answers most nearest-centre searches with one
/// cell lookup. Immutable once built, but for bury().
class SphereIndex {
 public:
  static constexpr std::uint32_t kLeafSize = 16;
  static constexpr int kWidth = 8;
  /// Child slot value of an unused slot (its box is empty: lo = +inf, hi = -inf).
  static constexpr std::int32_t kNoChild = INT32_MIN;

  /// Boxes of the centres below each child (index frame I of the sphere set, m). child[k] >= 0: an
  /// inner node; child[k] = -(l + 1): leaf l, the spheres [l * kLeafSize, min(size, (l + 1) *
  /// kLeafSize)).
  struct alignas(32) Node {
    float lo_x[kWidth], lo_y[kWidth], lo_z[kWidth];
    float hi_x[kWidth], hi_y[kWidth], hi_z[kWidth];
    std::int32_t child[kWidth];
  };

  SphereIndex() = default;
  /// Reorders `spheres` and builds the tree (O(n log n)) and, unless disabled, the candidate grid.
  /// `order`, when given, receives the reordering: position i holds input sphere (*order)[i].
  explicit SphereIndex(SphereSet spheres, const GridOptions& grid = {},
                       std::vector<std::uint32_t>* order = nullptr);

  /// The indexed spheres, in index order: witnesses and CSV rows use these positions.
  const SphereSet& spheres() const noexcept { return spheres_; }
  /// nodes()[0] is the root; empty for an empty set.
  const std::vector<Node>& nodes() const noexcept { return nodes_; }
  bool empty() const noexcept { return spheres_.empty(); }
  double radius() const noexcept { return spheres_.radius(); }
  /// Spheres [first, end) of leaf `leaf`.
  std::uint32_t leaf_first(std::uint32_t leaf) const noexcept { return leaf * kLeafSize; }
  std::uint32_t leaf_end(std::uint32_t leaf) const noexcept;
  /// Bound (m) on how much the float kernels can misjudge a centre distance of at most `limit` (m)
  /// from a query point given in double: 8 float epsilons (2^-24 each) of the largest |local
  /// coordinate| of the set plus the limit. collide() adds it to its contact tolerance. Derivation:
  /// a query within `limit` of some centre has |p_I| <= L + limit per axis (L: the set's largest
  /// |coordinate| in I), so rounding p_I to float moves it by <= sqrt(3) u (L + limit), u = 2^-24;
  /// the float differences, squares and sums give d2 within a factor (1 + 5u), and the rounded
  /// limit^2 loses a factor (1 - u): together < sqrt(3) u L + 6 u limit + O(u^2) <= 8 u (L +
  /// limit). The stored offsets themselves are exact (center() is defined from them).
  double rounding_allowance(double limit) const noexcept {
    return kRoundingEpsilons * 0x1p-24 * (max_local_ + limit);
  }
  /// Float epsilons of rounding_allowance().
  static constexpr double kRoundingEpsilons = 8.0;
  /// The candidate grid (empty when disabled or for an empty set).
  const CandidateGrid& grid() const noexcept { return grid_; }
  /// Tombstones the spheres at the given positions (index order): their stored centres move to
  /// SphereSet::kBuried, where no search finds them; the tree's boxes stay (still lower bounds on
  /// every live centre), and every grid cell that lists a block of a buried sphere becomes stale
  /// (CandidateGrid::kStale): its list may no longer hold the nearest live centre, so its answers
  /// only bound the tree walk that decides; its floors stay valid. Cost: one pass over the grid's
  /// cells. Used by LiveIndex (docs/queries.md, "Live updates").
  void bury(std::span<const std::uint32_t> positions);
  /// Bytes held by the tree and the grid (the sphere set is counted by SphereSet::memory_bytes).
  std::size_t memory_bytes() const noexcept {
    return nodes_.capacity() * sizeof(Node) + grid_.memory_bytes();
  }

 private:
  std::int32_t build(std::uint32_t first_leaf, std::uint32_t leaf_count);
  SphereSet spheres_;
  double max_local_ = 0.0;  ///< spheres_.max_local_coordinate() (m, frame I)
  std::vector<Node> nodes_;
  CandidateGrid grid_;
};

}  // namespace sphereguard
