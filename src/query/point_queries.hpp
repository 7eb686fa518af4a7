#pragma once
// Engine code: collide and nearest-centre for one query point already in the index frame I as
// floats, the inner step of collide(), distance() and the configuration batches (which compute
// their points in I directly). Grid first, the tree where the grid does not answer.
#include <cstdint>

#include "spheres/bvh_search.hpp"
#include "spheres/grid_search.hpp"

namespace sphereguard::internal {
inline namespace SPHEREGUARD_ISA_NS {  // one copy per instruction set (simd/isa.hpp)

/// True when some environment centre lies within `limit` (m, the widened centre-distance reach;
/// limit2 its square) of p (frame I). p must be finite (callers check where it enters).
inline bool point_collides(const SphereIndex& index, const float* p, float limit,
                           float limit2) noexcept {
  // Near the set p's grid cell answers (its clearance floor, else its blocks until the first
  // contact); outside the grid, or in a cell that defers to it, the tree does.
  const int near = grid_any_centre_within(index, p, limit, limit2);
  if (near >= 0) return near > 0;
  return any_centre_within(index, p, limit2);
}

/// The tree's nearest centre to p (frame I) below best2 (updating best2 and witness), `seed` >= 0
/// a sphere near p whose leaf is scanned first for a tight starting bound.
inline void tree_nearest_from(const SphereIndex& index, const float* p, float& best2,
                              std::int32_t& witness, std::int64_t seed) noexcept {
  if (seed >= 0) seed_from_leaf(index, static_cast<std::uint32_t>(seed), p, best2, witness);
  nearest_centre(index, p, best2, witness);
}

/// The nearest centre to p (frame I) with squared distance below best2: updates best2 and witness
/// (untouched when none). `seed` >= 0: a sphere near p (a neighbouring body's witness) whose leaf
/// gives the tree search a tight starting bound.
/// `list`: p's grid cell list (grid_cell_list), looked up beforehand.
inline void point_nearest(const SphereIndex& index, const GridCellList& list, const float* p,
                          float& best2, std::int32_t& witness, std::int64_t seed) noexcept {
  // Near the set the grid cell's candidate list answers exactly; elsewhere the tree does.
  if (grid_scan_nearest(index, list, p, best2, witness)) return;
  tree_nearest_from(index, p, best2, witness, seed);
}
inline void point_nearest(const SphereIndex& index, const float* p, float& best2,
                          std::int32_t& witness, std::int64_t seed) noexcept {
  point_nearest(index, grid_cell_list(index.grid(), p), p, best2, witness, seed);
}

}  // namespace SPHEREGUARD_ISA_NS
}  // namespace sphereguard::internal
