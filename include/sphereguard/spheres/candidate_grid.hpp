#pragma once
// The candidate grid: a uniform grid over the space around a sphere set whose every cell lists the
// 8-sphere blocks that can hold the nearest centre of some point of the cell, and a lower bound on
// the distance from the cell to every centre (docs/queries.md).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sphereguard {

/// How SphereIndex builds its candidate grid.
struct GridOptions {
  bool enabled = true;  ///< false: no grid, every nearest-centre search walks the tree
  double margin = 0.6;  ///< m: the grid covers the centres' bounds grown by this on every side
  /// Memory budget of the whole index, tree and grid (bytes per sphere): the grid gets what the
  /// tree leaves, and its cells are the smallest that fit.
  double bytes_per_sphere = 8.0;
  /// Opt-in floor for small sets, whose cells then are finer and their lists shorter: the budget
  /// is at least the smaller of small_set_bytes (bytes) and small_set_bytes_per_sphere a sphere.
  /// 0 (the default) keeps bytes_per_sphere at every size; 256 KiB binds below 32,768 spheres.
  double small_set_bytes = 0.0;
  double small_set_bytes_per_sphere = 64.0;
  /// The whole index's budget (bytes, tree and grid) for `spheres` spheres.
  double budget_bytes(std::size_t spheres) const noexcept {
    const auto n = static_cast<double>(spheres);
    const double floor = small_set_bytes_per_sphere * n < small_set_bytes
                             ? small_set_bytes_per_sphere * n
                             : small_set_bytes;
    return bytes_per_sphere * n > floor ? bytes_per_sphere * n : floor;
  }
  /// Grids of more than 32 times this many cells are sized on an estimate from this many sampled
  /// cells before the one full build (which is then usually the only one).
  std::int64_t sizing_samples = 4096;
};

/// Cells of edge `cell_size` (m, the sphere set's index frame I) over [origin, origin + dims *
/// cell_size). Cell c lists blocks base + entries[k] for k in [cells[c].first, cells[c].first +
/// count(c)); block b is the spheres [8b, 8b + 8) of the index order. A cell whose base is kTree
/// lists nothing: its queries walk the tree (its blocks were too far apart in index order for
/// 16-bit entries). A cell whose base has the kStale bit set lists, from base & ~kStale, blocks
/// that hold live centres but maybe not the nearest (SphereIndex::bury removed centres it listed):
/// its answers bound the tree walk that decides. Each octant of a cell keeps its clearance floor: a
/// lower bound on the distance from its points to any centre (0 for a tree cell).
class CandidateGrid {
 public:
  static constexpr std::uint32_t kBlock = 8;
  static constexpr std::uint32_t kTree = UINT32_MAX;
  /// Flag of a stale cell's base (block numbers stay below 2^29).
  static constexpr std::uint32_t kStale = 0x80000000u;

  struct Cell {
    std::uint32_t first = 0;  ///< first entry
    std::uint32_t base = 0;   ///< block of entry value 0 (| kStale when stale), or kTree
  };

  bool empty() const noexcept { return cells_.empty(); }
  /// Cell index of p_I (m, frame I), or -1 when p lies outside the grid (or is not finite).
  std::int64_t cell_of(const float* p_I) const noexcept {
    unsigned octant = 0;
    return cell_of(p_I, octant);
  }
  /// As cell_of(p_I), and p's octant of the cell: bit a set when p lies in the upper half of the
  /// cell along axis a (x, y, z).
  std::int64_t cell_of(const float* p_I, unsigned& octant) const noexcept {
    const float fx = (p_I[0] - origin_[0]) * inv_cell_, fy = (p_I[1] - origin_[1]) * inv_cell_,
                fz = (p_I[2] - origin_[2]) * inv_cell_;
    if (!(fx >= 0.0f && fy >= 0.0f && fz >= 0.0f && fx < dims_f_[0] && fy < dims_f_[1] &&
          fz < dims_f_[2]))
      return -1;
    const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy),
               iz = static_cast<std::int64_t>(fz);
    if (ix >= dims_[0] || iy >= dims_[1] || iz >= dims_[2]) return -1;
    octant = static_cast<unsigned>(fx - static_cast<float>(ix) >= 0.5f) |
             static_cast<unsigned>(fy - static_cast<float>(iy) >= 0.5f) << 1 |
             static_cast<unsigned>(fz - static_cast<float>(iz) >= 0.5f) << 2;
    return (iz * dims_[1] + iy) * dims_[0] + ix;
  }
  const Cell& cell(std::int64_t c) const noexcept { return cells_[static_cast<std::size_t>(c)]; }
  /// Number of entries of cell c.
  std::uint32_t count(std::int64_t c) const noexcept {
    return cells_[static_cast<std::size_t>(c) + 1].first -
           cells_[static_cast<std::size_t>(c)].first;
  }
  const std::uint16_t* entries() const noexcept { return entries_.data(); }
  /// Lower bound (m, frame I) on the distance from every point p_I that cell_of() maps to octant
  /// `octant` of cell c to every centre of the set, float rounding of the lookup included: a query
  /// whose reach does not exceed it touches nothing.
  float clearance_floor(std::int64_t c, unsigned octant) const noexcept {
    return static_cast<float>(floor_steps(c, octant)) * floor_unit_;
  }
  /// The stored floor of octant `octant` of cell c in floor units: clearance_floor is it times
  /// floor_unit().
  std::uint32_t floor_steps(std::int64_t c, unsigned octant) const noexcept {
    return static_cast<std::uint32_t>(
        floors_[static_cast<std::size_t>(c)] >> (kFloorBits * octant) & kFloorMax);
  }
  /// The fewest floor units whose clearance_floor is >= limit (m): kFloorMax + 1 when none is.
  std::uint32_t floor_steps_reaching(float limit) const noexcept {
    std::uint32_t steps = 0;
    while (steps <= kFloorMax && static_cast<float>(steps) * floor_unit_ < limit) ++steps;
    return steps;
  }
  /// 1 / cell_size as cell_of() multiplies by it (float), and the grid's dimensions as floats.
  float inv_cell() const noexcept { return inv_cell_; }
  const float* dims_f() const noexcept { return dims_f_; }
  /// Lower bound (m) on the distance from every finite point that cell_of() leaves outside the
  /// grid to every centre (about the margin, the float rounding of the lookup included).
  float outside_floor() const noexcept { return outside_floor_; }
  /// The unit (m) of the stored floors (cell_size / kFloorSteps); floors saturate at kFloorMax.
  float floor_unit() const noexcept { return floor_unit_; }
  /// A cell's 8 octant floors share 64 bits: 8 bits each, in units of cell_size / 128 (so up to
  /// 255/128 of a cell).
  static constexpr unsigned kFloorBits = 8;
  static constexpr std::uint64_t kFloorMax = (1u << kFloorBits) - 1;
  static constexpr double kFloorSteps = 128.0;
  double cell_size() const noexcept { return cell_size_; }
  const std::int64_t* dims() const noexcept { return dims_; }
  const float* origin() const noexcept { return origin_; }
  std::size_t cell_count() const noexcept { return cells_.empty() ? 0 : cells_.size() - 1; }
  std::size_t entry_count() const noexcept { return entries_.size(); }
  /// Full builds the sizing made before this grid fitted its budget (1 unless the estimate of
  /// its size was off by more than its margin; 0 for an empty grid).
  int builds() const noexcept { return builds_; }
  /// Bytes held by the grid.
  std::size_t memory_bytes() const noexcept {
    return cells_.capacity() * sizeof(Cell) + entries_.capacity() * sizeof(std::uint16_t) +
           floors_.capacity() * sizeof(std::uint64_t);
  }

 private:
  friend class CandidateGridBuilder;
  float origin_[3] = {0, 0, 0};
  float inv_cell_ = 0.0f;
  float floor_unit_ = 0.0f;
  float outside_floor_ = 0.0f;
  float dims_f_[3] = {0, 0, 0};
  double cell_size_ = 0.0;
  int builds_ = 0;
  std::int64_t dims_[3] = {0, 0, 0};
  std::vector<Cell> cells_;  ///< one per cell plus an end sentinel
  std::vector<std::uint16_t> entries_;
  std::vector<std::uint64_t> floors_;  ///< per cell: its octant floors, kFloorBits each
};

}  // namespace sphereguard
