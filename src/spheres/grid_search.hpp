#pragma once
// Engine code: the nearest centre of a query point, and whether some centre lies within reach,
// from its candidate-grid cell (one cell lookup, then one SIMD step per listed 8-sphere block).
// Tests check both against brute force.
#include <cstdint>

#include "simd/float8.hpp"
#include "sphereguard/spheres/sphere_index.hpp"
#include "spheres/bvh_search.hpp"

namespace sphereguard::internal {
inline namespace SPHEREGUARD_ISA_NS {  // one copy per instruction set (simd/isa.hpp)

/// As nearest_centre, answered from p's grid cell: false (best2 and witness untouched) when p lies
/// outside the grid or its cell defers to the tree; false too for a stale cell (a bury), after
/// lowering best2 to its list's nearest live centre: a bound for the tree walk that must follow.
inline bool grid_nearest_centre(const SphereIndex& index, const float* p, float& best2,
                                std::int32_t& witness) noexcept {
  const CandidateGrid& grid = index.grid();
  if (grid.empty()) return false;
  const std::int64_t c = grid.cell_of(p);
  if (c < 0) return false;
  const CandidateGrid::Cell& cell = grid.cell(c);
  if (cell.base == CandidateGrid::kTree) return false;
  const std::uint32_t base = cell.base & ~CandidateGrid::kStale;
  const SphereSet& s = index.spheres();
  const auto n = static_cast<std::uint32_t>(s.size());
  const float *xs = s.x(), *ys = s.y(), *zs = s.z();
  const detail::Point8 q = detail::broadcast_point(p);
  simd::Float8 best = simd::broadcast(best2);
  // Per lane: the entry number (counted from 0) of the block that gave that lane's best.
  simd::Int8 best_entry = simd::broadcast_int(-1), entry_number = simd::broadcast_int(0);
  const simd::Int8 one = simd::broadcast_int(1);
  float tail2 = best2;  // the last block when it holds fewer than 8 spheres
  std::int32_t tail_id = -1;
  const std::uint16_t* const entries = grid.entries() + cell.first;
  const std::uint32_t count = grid.count(c);
  for (std::uint32_t e = 0; e < count; ++e, entry_number = simd::add(entry_number, one)) {
    const std::uint32_t first = (base + entries[e]) * CandidateGrid::kBlock;
    if (first + CandidateGrid::kBlock > n) {
      for (std::uint32_t j = first; j < n; ++j) {
        const float d2 = detail::scalar_distance2(s, j, p);
        if (d2 < tail2) {
          tail2 = d2;
          tail_id = static_cast<std::int32_t>(j);
        }
      }
      continue;
    }
    const simd::Float8 dx = simd::loadu(xs + first) - q.x, dy = simd::loadu(ys + first) - q.y,
                       dz = simd::loadu(zs + first) - q.z;
    const simd::Float8 d2 = dx * dx + dy * dy + dz * dz;
    best_entry = simd::select_less(d2, best, entry_number, best_entry);
    best = simd::min(d2, best);
  }
  const simd::Float8 m = simd::hmin(best);
  const float nearest = simd::first(m);
  if (nearest < best2) {
    alignas(32) std::int32_t which[8];
    simd::store_int(which, best_entry);
    const int lane = __builtin_ctz(static_cast<unsigned>(simd::equal_mask(best, m)));
    witness = static_cast<std::int32_t>((base + entries[which[lane]]) * CandidateGrid::kBlock +
                                        static_cast<std::uint32_t>(lane));
    best2 = nearest;
  }
  if (tail2 < best2) {
    best2 = tail2;
    witness = tail_id;
  }
  return cell.base < CandidateGrid::kStale;
}

/// As any_centre_within (some centre with squared distance < limit2 from p), answered from p's grid
/// cell: 1 when there is one, 0 when there is none, -1 (not answered) when p is not finite, lies in
/// a cell that defers to the tree, or lies outside the grid with a reach beyond the grid's outside
/// floor. `limit` (m) is the reach: when the clearance floor of p's octant of the cell is no
/// smaller, nothing is scanned. Otherwise the cell's blocks are scanned until the first contact:
/// they hold p's nearest centre, so a centre within reach exists exactly when one of them is.
inline int grid_any_centre_within(const SphereIndex& index, const float* p, float limit,
                                  float limit2) noexcept {
  const CandidateGrid& grid = index.grid();
  if (grid.empty()) return -1;
  unsigned octant = 0;
  const std::int64_t c = grid.cell_of(p, octant);
  if (c < 0) {
    const bool finite = p[0] - p[0] == 0.0f && p[1] - p[1] == 0.0f && p[2] - p[2] == 0.0f;
    return finite && grid.outside_floor() >= limit ? 0 : -1;
  }
  if (grid.clearance_floor(c, octant) >= limit) return 0;
  const CandidateGrid::Cell& cell = grid.cell(c);
  if (cell.base == CandidateGrid::kTree) return -1;
  // A stale cell (a bury): a contact in its list is real, its absence proves nothing.
  const std::uint32_t base = cell.base & ~CandidateGrid::kStale;
  const int none = cell.base < CandidateGrid::kStale ? 0 : -1;
  const SphereSet& s = index.spheres();
  const auto n = static_cast<std::uint32_t>(s.size());
  const float *xs = s.x(), *ys = s.y(), *zs = s.z();
  const detail::Point8 q = detail::broadcast_point(p);
  const simd::Float8 reach2 = simd::broadcast(limit2);
  const std::uint16_t* const entries = grid.entries() + cell.first;
  const std::uint32_t count = grid.count(c);
  // Lanes within reach of the block starting at sphere `first` (a full block).
  auto near = [&](std::uint32_t first) {
    const simd::Float8 dx = simd::loadu(xs + first) - q.x, dy = simd::loadu(ys + first) - q.y,
                       dz = simd::loadu(zs + first) - q.z;
    return simd::less_mask(dx * dx + dy * dy + dz * dz, reach2);
  };
  // Two blocks a step, one branch for both; the set's last block, when short, on its own.
  std::uint32_t e = 0;
  for (; e + 2 <= count; e += 2) {
    const std::uint32_t a = (base + entries[e]) * CandidateGrid::kBlock,
                        b = (base + entries[e + 1]) * CandidateGrid::kBlock;
    if (b + CandidateGrid::kBlock > n) break;  // entries ascend: only b can be the short one
    if ((near(a) | near(b)) != 0) return 1;
  }
  for (; e < count; ++e) {
    const std::uint32_t first = (base + entries[e]) * CandidateGrid::kBlock;
    if (first + CandidateGrid::kBlock <= n) {
      if (near(first) != 0) return 1;
      continue;
    }
    for (std::uint32_t j = first; j < n; ++j) {
      if (detail::scalar_distance2(s, j, p) < limit2) return 1;
    }
  }
  return none;
}

}  // namespace SPHEREGUARD_ISA_NS
}  // namespace sphereguard::internal
