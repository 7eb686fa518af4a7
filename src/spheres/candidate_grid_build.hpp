#pragma once
// Builds a SphereIndex's candidate grid (called by the SphereIndex constructor once the tree
// exists).
#include <span>

#include "simd/kernels.hpp"
#include "sphereguard/spheres/candidate_grid.hpp"
#include "sphereguard/spheres/sphere_index.hpp"

namespace sphereguard {

/// The grid for `index` (whose tree, of `tree_bytes`, must be built): the smallest cells that keep
/// tree and grid within the budget of options.bytes_per_sphere.
/// Every cell lists each block that holds, for some point of the cell, a centre at least as near
/// as every other centre (a superset found by a conservative dominance test; docs/queries.md).
CandidateGrid build_candidate_grid(const SphereIndex& index, const GridOptions& options,
                                   std::size_t tree_bytes);

/// As above, with the builder's kernels of `kernels` (the same grid for every instruction set;
/// tests build it with each).
CandidateGrid build_candidate_grid(const SphereIndex& index, const GridOptions& options,
                                   std::size_t tree_bytes, const internal::Kernels& kernels);

}  // namespace sphereguard

namespace sphereguard {

/// Makes every cell of `grid` that lists one of `blocks` (sorted, unique) defer to the tree.
void defer_blocks_to_tree(CandidateGrid& grid, std::span<const std::uint32_t> blocks);

}  // namespace sphereguard
