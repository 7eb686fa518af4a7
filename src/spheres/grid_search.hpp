#pragma once
// Engine code: the nearest centre of a query point, and whether some centre lies within reach,
// from its candidate-grid cell (one cell lookup, then one SIMD step per listed 8-sphere block).
// Tests check both against brute force.
#include <algorithm>
#include <bit>
#include <cstdint>

#include "simd/float8.hpp"
#include "sphereguard/spheres/sphere_index.hpp"
#include "spheres/bvh_search.hpp"

namespace sphereguard::internal {
inline namespace SPHEREGUARD_ISA_NS {  // one copy per instruction set (simd/isa.hpp)

/// A query point's candidate list, as grid_cell_list finds it and grid_scan_nearest scans it: the
/// blocks base + entries[k], k < count. `answers`: -1 no list (p outside the grid, not finite, in a
/// cell that defers to the tree, or no grid), 0 a stale list (a bury: it bounds the nearest live
/// centre from above), 1 a list that holds p's nearest centre.
struct GridCellList {
  const std::uint16_t* entries;
  std::uint32_t count;
  std::uint32_t base;
  int answers;
};

/// p's (frame I) cell list: the lookup alone, so that a caller can look up several points before
/// it scans (their loads overlap, and each scan's length is known when it starts).
inline GridCellList grid_cell_list(const CandidateGrid& grid, const float* p) noexcept {
  constexpr GridCellList kNone{nullptr, 0, 0, -1};
  if (grid.empty()) return kNone;
  const std::int64_t c = grid.cell_of(p);
  if (c < 0) return kNone;
  const CandidateGrid::Cell& cell = grid.cell(c);
  if (cell.base == CandidateGrid::kTree) return kNone;
  return {grid.entries() + cell.first, grid.count(c), cell.base & ~CandidateGrid::kStale,
          cell.base < CandidateGrid::kStale ? 1 : 0};
}

/// A list scan before its horizontal step (grid_scan_lanes, then grid_scan_finish): per lane of
/// the 16 the smallest squared distance (m^2) and the step (counted from 0) that gave it, and the
/// set's short last block's nearest, scanned on its own.
struct GridScanLanes {
  simd::Float16 best;
  simd::Int16 best_step;
  float tail2;
  std::int32_t tail_id;
};

/// The lanes of a scan of p's cell list `list` (grid_cell_list(grid, p)) for centres nearer than
/// best2 (m^2); nothing is read without a list. Split from grid_scan_finish so that a caller can
/// run several points' scans before their horizontal steps (the points' chains overlap).
inline void grid_scan_lanes(const SphereIndex& index, const GridCellList& list, const float* p,
                            float best2, GridScanLanes& out) noexcept {
  out.best = simd::broadcast16(best2);
  out.best_step = simd::broadcast_int16(-1);
  out.tail2 = best2;  // the set's last block when it holds fewer than 8 spheres
  out.tail_id = -1;
  if (list.answers < 0) return;
  const std::uint32_t base = list.base;
  const SphereSet& s = index.spheres();
  const auto n = static_cast<std::uint32_t>(s.size());
  const float *xs = s.x(), *ys = s.y(), *zs = s.z();
  const std::uint16_t* const entries = list.entries;
  std::uint32_t count = list.count;
  // Entries ascend: only the last can be the short block; it is scanned on its own.
  if (count > 0 && (base + entries[count - 1] + 1) * CandidateGrid::kBlock > n) {
    --count;
    for (std::uint32_t j = (base + entries[count]) * CandidateGrid::kBlock; j < n; ++j) {
      const float d2 = detail::scalar_distance2(s, j, p);
      if (d2 < out.tail2) {
        out.tail2 = d2;
        out.tail_id = static_cast<std::int32_t>(j);
      }
    }
  }
  // Two blocks a step in 16 lanes (an odd last block twice).
  const simd::Float16 qx = simd::broadcast16(p[0]), qy = simd::broadcast16(p[1]),
                      qz = simd::broadcast16(p[2]);
  simd::Float16 best = out.best;
  simd::Int16 best_step = out.best_step, step = simd::broadcast_int16(0);
  const simd::Int16 one = simd::broadcast_int16(1);
  const std::uint32_t last = count - 1;  // (unused when count is 0)
  for (std::uint32_t e = 0; e < count; e += 2, step = simd::add(step, one)) {
    const std::uint32_t a = (base + entries[e]) * CandidateGrid::kBlock,
                        b = (base + entries[std::min(e + 1, last)]) * CandidateGrid::kBlock;
    const simd::Float16 d2 =
        simd::norm2(simd::loadu_pair(xs + a, xs + b) - qx, simd::loadu_pair(ys + a, ys + b) - qy,
                    simd::loadu_pair(zs + a, zs + b) - qz);
    best_step = simd::select_less(d2, best, step, best_step);
    best = simd::min(d2, best);
  }
  out.best = best;
  out.best_step = best_step;
}

/// The horizontal step of grid_scan_lanes(index, list, p, best2, lanes): as grid_scan_nearest.
inline bool grid_scan_finish(const GridCellList& list, const GridScanLanes& lanes, float& best2,
                             std::int32_t& witness) noexcept {
  if (list.answers < 0) return false;
  // Of the centres at the minimum, the one of the lowest lane of its block, then of the first
  // entry (the choice of a one-block-a-step scan): lanes l and l + 8 hold lane l of the even and of
  // the odd entries, so that lane l's entry is 2 step + l / 8. (An odd list's last block, taken
  // twice, reaches lane l + 8 only where lane l, an earlier or the same entry, is at the minimum
  // too.) Lists span fewer than 2^16 blocks, so the entry fits the key's 29 bits.
  const std::uint64_t key = simd::min_lane_key(lanes.best, lanes.best_step);
  const float nearest = std::bit_cast<float>(static_cast<std::uint32_t>(key >> 32));
  if (nearest < best2) {
    const auto lane = static_cast<std::uint32_t>(key >> 29 & 7u);
    const auto e = static_cast<std::uint32_t>(key & ((1u << 29) - 1));
    witness =
        static_cast<std::int32_t>((list.base + list.entries[e]) * CandidateGrid::kBlock + lane);
    best2 = nearest;
  }
  if (lanes.tail2 < best2) {
    best2 = lanes.tail2;
    witness = lanes.tail_id;
  }
  return list.answers > 0;
}

/// As nearest_centre over the blocks of p's cell list `list` (grid_cell_list(grid, p)): false
/// (best2 and witness untouched) without a list; false too for a stale list, after lowering best2
/// to its nearest live centre: a bound for the tree walk that must follow.
inline bool grid_scan_nearest(const SphereIndex& index, const GridCellList& list, const float* p,
                              float& best2, std::int32_t& witness) noexcept {
  GridScanLanes lanes;
  grid_scan_lanes(index, list, p, best2, lanes);
  return grid_scan_finish(list, lanes, best2, witness);
}

/// As nearest_centre, answered from p's grid cell: false (best2 and witness untouched) when p lies
/// outside the grid or its cell defers to the tree; false too for a stale cell (a bury), after
/// lowering best2 to its list's nearest live centre: a bound for the tree walk that must follow.
inline bool grid_nearest_centre(const SphereIndex& index, const float* p, float& best2,
                                std::int32_t& witness) noexcept {
  return grid_scan_nearest(index, grid_cell_list(index.grid(), p), p, best2, witness);
}

/// Of the lanes `wanted` of 8 points (x[l], y[l], z[l], frame I), those that the point's octant
/// floor does not clear: bit l is clear exactly when the point lies in a grid cell whose octant
/// floor is at least `min_steps` floor units (CandidateGrid::floor_steps_reaching of the reach),
/// where grid_any_centre_within answers 0 without a scan; set otherwise (outside the grid, a NaN
/// lane, an empty grid), where the full test decides. The cell and octant are cell_of's, computed
/// in the lanes with its float steps.
inline unsigned grid_floor_misses(const CandidateGrid& grid, const float* x, const float* y,
                                  const float* z, std::uint32_t min_steps,
                                  unsigned wanted) noexcept {
  if (grid.empty()) return wanted;
  const float* o = grid.origin();
  const float* df = grid.dims_f();
  const simd::Float8 inv = simd::broadcast(grid.inv_cell()), zero = simd::zero(),
                     half = simd::broadcast(0.5f);
  const simd::Float8 f[3] = {(simd::loadu(x) - simd::broadcast(o[0])) * inv,
                             (simd::loadu(y) - simd::broadcast(o[1])) * inv,
                             (simd::loadu(z) - simd::broadcast(o[2])) * inv};
  unsigned inside = 0xffu, upper[3];
  alignas(32) std::int32_t cell[3][8];
  for (int a = 0; a < 3; ++a) {
    const simd::Float8 dims = simd::broadcast(df[a]);
    inside &=
        static_cast<unsigned>(simd::greater_equal_mask(f[a], zero) & simd::less_mask(f[a], dims));
    // Clamped first, so that no lane converts out of range (max(0, NaN) is 0 in every ISA).
    const simd::Int8 i = simd::truncate(simd::min(dims, simd::max(zero, f[a])));
    simd::store_int(cell[a], i);
    upper[a] = static_cast<unsigned>(simd::greater_equal_mask(f[a] - simd::to_float(i), half));
  }
  const std::int64_t* dims = grid.dims();
  unsigned misses = ~inside & wanted;
  for (unsigned m = inside & wanted; m != 0; m &= m - 1) {
    const unsigned l = static_cast<unsigned>(__builtin_ctz(m));
    const std::int64_t ix = cell[0][l], iy = cell[1][l], iz = cell[2][l];
    const unsigned octant =
        (upper[0] >> l & 1u) | (upper[1] >> l & 1u) << 1 | (upper[2] >> l & 1u) << 2;
    const bool in_grid = ix < dims[0] && iy < dims[1] && iz < dims[2];
    const bool clear =
        in_grid && grid.floor_steps((iz * dims[1] + iy) * dims[0] + ix, octant) >= min_steps;
    misses |= static_cast<unsigned>(!clear) << l;
  }
  return misses;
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
