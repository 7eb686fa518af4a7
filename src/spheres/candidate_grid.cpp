#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "simd/kernels.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/core/huge_page_allocator.hpp"
#include "spheres/candidate_grid_build.hpp"
#include "spheres/grid_box.hpp"

namespace sphereguard {

namespace {

using internal::GridBox;

// The sampled sizing aims its estimate at this fraction of the budget, within kSizingTolerance
// (relative): the margin absorbs the sample's error, so the full build fits the first time.
constexpr double kSizingTarget = 0.975;
constexpr double kSizingTolerance = 0.0075;
constexpr int kSizingSteps = 10;  // at most this many estimates

// The bounds of the index's centres (m, frame I): the union of its root's child boxes, which
// are the centres' exact float minima and maxima (read once, not a pass over the set per use).
void centre_bounds(const SphereIndex& index, float lo[3], float hi[3]) {
  const SphereIndex::Node& root = index.nodes().front();
  const float* low[3] = {root.lo_x, root.lo_y, root.lo_z};
  const float* high[3] = {root.hi_x, root.hi_y, root.hi_z};
  for (int a = 0; a < 3; ++a) {
    lo[a] = *std::min_element(low[a], low[a] + SphereIndex::kWidth);
    hi[a] = *std::max_element(high[a], high[a] + SphereIndex::kWidth);
  }
}

// Sorts a cell's blocks as grid_cell_blocks returns them: in walk order, which visits subtrees
// from the last child to the first and a node's leaves first to last, so reversed they are
// ascending but for short runs; an insertion sort then moves few entries (std::sort for long
// lists).
void sort_walk_blocks(std::vector<std::uint32_t>& blocks) {
  if (blocks.size() > 96) {
    std::sort(blocks.begin(), blocks.end());
    return;
  }
  std::reverse(blocks.begin(), blocks.end());
  for (std::size_t i = 1; i < blocks.size(); ++i) {
    const std::uint32_t b = blocks[i];
    std::size_t j = i;
    for (; j > 0 && blocks[j - 1] > b; --j) blocks[j] = blocks[j - 1];
    blocks[j] = b;
  }
}

class Builder {
 public:
  // `cache`: find the nearest centre of every lattice point up front (a full build); otherwise
  // search them as cells ask (a sample of cells).
  // The tree searches, walks and floors run the kernels of `kernels`.
  Builder(const SphereIndex& index, const internal::Kernels& kernels, const float origin[3],
          double cell, const std::int64_t dims[3], bool cache = true)
      : index_(index), kernels_(kernels), cell_(cell) {
    for (int a = 0; a < 3; ++a) {
      origin_[a] = origin[a];
      dims_[a] = dims[a];
    }
    if (cache) lattice_nearest();
  }

  // Sorted blocks of cell (ix, iy, iz): one tree walk pruned for the whole cell, then each block
  // that survives is tested on the cell's 8 sub-cells (their middles' nearest centres found among
  // the survivors) until one keeps it.
  void cell_blocks(std::int64_t ix, std::int64_t iy, std::int64_t iz,
                   std::vector<std::uint32_t>& blocks) const {
    // The nearest centres of the cell's 3 x 3 x 3 lattice points (the corners of the cell and of
    // its sub-cells, and its middle): point (2 ix + a, 2 iy + b, 2 iz + c) at (c * 3 + b) * 3 + a.
    // Each point not cached is searched with the previous one's centre as the first bound.
    std::int32_t near[27];
    std::int32_t previous = -1;
    for (int c = 0; c < 3; ++c) {
      for (int b = 0; b < 3; ++b) {
        for (int a = 0; a < 3; ++a) {
          previous = near[(c * 3 + b) * 3 + a] =
              lattice_at(2 * ix + a, 2 * iy + b, 2 * iz + c, previous);
        }
      }
    }
    GridBox whole;
    make_box(2 * ix, 2 * iy, 2 * iz, 0, 2, near, whole);
    GridBox subs[8];
    for (int s = 0; s < 8; ++s) {
      const int a = s & 1, b = (s >> 1) & 1, c = s >> 2;
      make_box(2 * ix + a, 2 * iy + b, 2 * iz + c, (c * 3 + b) * 3 + a, 1, near, subs[s]);
    }
    // The walk into the vector's room; when the cell needs more, again with the room it asked.
    blocks.resize(std::max<std::size_t>(blocks.capacity(), 64));
    std::size_t found =
        kernels_.grid_cell_blocks(index_, whole, subs, blocks.data(), blocks.size());
    if (found > blocks.size()) {
      blocks.resize(found);
      found = kernels_.grid_cell_blocks(index_, whole, subs, blocks.data(), blocks.size());
    }
    blocks.resize(found);
    sort_walk_blocks(blocks);
    blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
  }

 private:
  float lattice_coord(int a, std::int64_t i) const {
    return static_cast<float>(origin_[a] + static_cast<double>(i) * 0.5 * cell_);
  }
  std::size_t lattice_id(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return static_cast<std::size_t>((k * (2 * dims_[1] + 1) + j) * (2 * dims_[0] + 1) + i);
  }
  // Nearest centre of p; `near`, a centre close to p (or -1), seeds the search with a tight bound.
  std::int32_t nearest(const float* p, std::int32_t near) const {
    float best2 = std::numeric_limits<float>::infinity();
    std::int32_t witness = -1;
    kernels_.tree_nearest(index_, p, best2, witness, near);
    return witness;
  }
  // Nearest centre of lattice point (i, j, k): cached, or searched (seeded by `near`, as nearest).
  std::int32_t lattice_at(std::int64_t i, std::int64_t j, std::int64_t k, std::int32_t near) const {
    if (!lattice_.empty()) return lattice_[lattice_id(i, j, k)];
    const float p[3] = {lattice_coord(0, i), lattice_coord(1, j), lattice_coord(2, k)};
    return nearest(p, near);
  }
  // Nearest centre of every corner of the half-cell lattice (shared by up to 8 sub-cells).
  void lattice_nearest() {
    const std::int64_t nx = 2 * dims_[0] + 1, ny = 2 * dims_[1] + 1, nz = 2 * dims_[2] + 1;
    lattice_.resize(static_cast<std::size_t>(nx * ny * nz));
    // In rows along x (a thin set has few layers along z: rows balance the threads).
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nz * ny), [&](const auto& range) {
      for (std::int64_t row = range.begin(); row != range.end(); ++row) {
        const std::int64_t j = row % ny, k = row / ny;
        std::int32_t previous = -1;
        for (std::int64_t i = 0; i < nx; ++i) {
          const float p[3] = {lattice_coord(0, i), lattice_coord(1, j), lattice_coord(2, k)};
          previous = lattice_[lattice_id(i, j, k)] = nearest(p, previous);
        }
      }
    });
  }
  // The box of lattice points (i, j, k) + step * {0, 1}^3 (step 1: a sub-cell, 2: a cell), with
  // the nearest centres of its corners and (a cell) of its middle as dominators; the corner limits
  // only for a cell (the tree walk's box tests; a sub-cell's spheres are tested by the affine
  // bound). near: the cell's lattice points' nearest centres (cell_blocks), (i, j, k) at near[at].
  void make_box(std::int64_t i, std::int64_t j, std::int64_t k, int at, int step,
                const std::int32_t (&near)[27], GridBox& sub) const {
    const SphereSet& s = index_.spheres();
    std::int32_t ids[9];
    int n = 0;
    auto add = [&](std::int32_t id) {
      if (std::find(ids, ids + n, id) == ids + n) ids[n++] = id;
    };
    const float ends[3][2] = {{lattice_coord(0, i), lattice_coord(0, i + step)},
                              {lattice_coord(1, j), lattice_coord(1, j + step)},
                              {lattice_coord(2, k), lattice_coord(2, k + step)}};
    for (int c = 0; c < 8; ++c) {
      float* q = sub.corner_xyz[c];
      q[0] = ends[0][c & 1];
      q[1] = ends[1][(c >> 1) & 1];
      q[2] = ends[2][c >> 2];
      add(near[at + step * ((c >> 2) * 9 + ((c >> 1) & 1) * 3 + (c & 1))]);
    }
    const float centre[3] = {(sub.corner_xyz[0][0] + sub.corner_xyz[7][0]) * 0.5f,
                             (sub.corner_xyz[0][1] + sub.corner_xyz[7][1]) * 0.5f,
                             (sub.corner_xyz[0][2] + sub.corner_xyz[7][2]) * 0.5f};
    // A cell's middle is a lattice point; a sub-cell's is not: the walk finds its nearest centre
    // among the blocks the cell keeps (grid_cell_blocks).
    if (step == 2) add(near[13]);
    sub.dominators = n;
    float half = 0.0f;  // the largest |corner - centre| over corners and axes
    for (int a = 0; a < 3; ++a) {
      half = std::max({half, std::abs(ends[a][0] - centre[a]), std::abs(ends[a][1] - centre[a])});
    }
    sub.half = half * (1.0f + 1e-6f);
    for (int a = 0; a < 3; ++a) sub.centre[a] = centre[a];
    for (int t = 0; t < n; ++t) {
      const auto id = static_cast<std::size_t>(ids[t]);
      for (int c = 0; c < 8 && step == 2; ++c) {
        const float dx = sub.corner_xyz[c][0] - s.x()[id], dy = sub.corner_xyz[c][1] - s.y()[id],
                    dz = sub.corner_xyz[c][2] - s.z()[id];
        const float d2 = dx * dx + dy * dy + dz * dz;
        sub.limit2[t][c] =
            d2 * (1.0f + internal::kDominanceRelativeSlack) + internal::kDominanceAbsoluteSlack;
      }
      for (int a = 0; a < 3; ++a)
        sub.dom[t][a] = (a == 0 ? s.x() : a == 1 ? s.y() : s.z())[id] - centre[a];
      sub.dom2[t] = sub.dom[t][0] * sub.dom[t][0] + sub.dom[t][1] * sub.dom[t][1] +
                    sub.dom[t][2] * sub.dom[t][2];
    }
  }
  const SphereIndex& index_;
  const internal::Kernels& kernels_;
  double origin_[3];
  double cell_;
  std::int64_t dims_[3];
  // Nearest centre of each half-cell lattice point (huge pages: millions of points, written once).
  std::vector<std::int32_t, HugePageAllocator<std::int32_t>> lattice_;
};

// The clearance floors of the 8 octants of the cell [lo, lo + cell)^3 (m, frame I) listing
// `blocks` (which hold the nearest centre of every point of the cell), packed as CandidateGrid
// stores them: per octant the smallest distance from its box to a centre of those blocks (the
// kernel's, in float: the slack covers the rounding), so no centre is nearer. Lowered by `slack`
// (m) and a relative 1e-5 for the float rounding of the cell lookup and of the query's squared
// distances, then rounded down to whole units (saturating).
std::uint64_t octant_floors(const SphereIndex& index, const internal::Kernels& kernels,
                            const std::vector<std::uint32_t>& blocks, const double lo[3],
                            double cell, double slack, double unit) {
  float low[3], mid[3], high[3];
  for (int a = 0; a < 3; ++a) {
    low[a] = static_cast<float>(lo[a]);
    mid[a] = static_cast<float>(lo[a] + 0.5 * cell);
    high[a] = static_cast<float>(lo[a] + cell);
  }
  float best2[8];
  kernels.grid_octant_nearest2(index, blocks.data(), blocks.size(), low, mid, high, best2);
  std::uint64_t packed = 0;
  for (unsigned o = 0; o < 8; ++o) {
    const double nearest = std::sqrt(static_cast<double>(best2[o]));
    const double floor = nearest * (1.0 - 1e-5) - slack;
    const double steps =
        floor > 0.0 ? std::min(std::floor(floor / unit), double{CandidateGrid::kFloorMax}) : 0.0;
    packed |= static_cast<std::uint64_t>(steps) << (CandidateGrid::kFloorBits * o);
  }
  return packed;
}

}  // namespace

class CandidateGridBuilder {
 public:
  // Cells listing one of `blocks` (sorted, unique) become stale: their lists still bound the
  // nearest live centre from above, the tree decides. A cell's entries ascend, so a cell whose
  // block range misses [blocks.front(), blocks.back()] is passed over in O(1); the others test each
  // entry against a bitmap of the blocks.
  static void defer(CandidateGrid& grid, std::span<const std::uint32_t> blocks) {
    if (blocks.empty()) return;
    const std::uint32_t low = blocks.front(), high = blocks.back();
    std::vector<bool> listed(high - low + 1, false);
    for (const std::uint32_t b : blocks) listed[b - low] = true;
    const std::size_t cells = grid.cell_count();
    for (std::size_t c = 0; c < cells; ++c) {
      CandidateGrid::Cell& cell = grid.cells_[c];
      const std::uint32_t begin = cell.first, end = grid.cells_[c + 1].first;
      if (cell.base >= CandidateGrid::kStale || begin == end) continue;  // tree or stale
      if (cell.base + grid.entries_[end - 1] < low || cell.base + grid.entries_[begin] > high)
        continue;
      for (std::uint32_t e = begin; e < end; ++e) {
        const std::uint32_t b = cell.base + grid.entries_[e];
        if (b >= low && b <= high && listed[b - low]) {
          cell.base |= CandidateGrid::kStale;
          break;
        }
      }
    }
  }

  // Records that `grid` took `builds` full builds to fit its budget.
  static void count_builds(CandidateGrid& grid, int builds) { grid.builds_ = builds; }

  // An empty grid of cells of side `cell` over the set's bounds plus the margin.
  static CandidateGrid frame(const SphereIndex& index, const GridOptions& options, double cell) {
    float lo[3], hi[3];
    centre_bounds(index, lo, hi);
    CandidateGrid grid;
    grid.cell_size_ = cell;
    grid.inv_cell_ = static_cast<float>(1.0 / cell);
    for (int a = 0; a < 3; ++a) {
      grid.origin_[a] = static_cast<float>(lo[a] - options.margin);
      const double extent = static_cast<double>(hi[a]) - lo[a] + 2.0 * options.margin;
      grid.dims_[a] =
          std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(extent / cell)));
      grid.dims_f_[a] = static_cast<float>(grid.dims_[a]);
    }
    return grid;
  }

  // The bytes of `grid` (an empty frame) once built, estimated from `samples` cells drawn over it.
  static double estimate_bytes(const SphereIndex& index, const internal::Kernels& kernels,
                               const CandidateGrid& grid, std::int64_t samples) {
    const double cell = grid.cell_size_;
    const std::int64_t nx = grid.dims_[0], ny = grid.dims_[1], nz = grid.dims_[2];
    const std::int64_t total = nx * ny * nz;
    const std::int64_t n = samples;
    const Builder builder(index, kernels, grid.origin_, cell, grid.dims_, /*cache=*/false);
    std::vector<std::size_t> entries(static_cast<std::size_t>(n));
    // Cells at the points of the R3 low-discrepancy sequence over the grid's box: evenly spread
    // (less noise than random cells), deterministic, and at the same places for every cell size,
    // so that successive estimates differ by the cell size, not by the sample.
    constexpr double kG = 1.22074408460575947536;  // the real root of g^4 = g + 1
    constexpr double kStep[3] = {1.0 / kG, 1.0 / (kG * kG), 1.0 / (kG * kG * kG)};
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n), [&](const auto& range) {
      std::vector<std::uint32_t> blocks;
      for (std::int64_t t = range.begin(); t != range.end(); ++t) {
        std::int64_t ijk[3];
        for (int a = 0; a < 3; ++a) {
          const double u = 0.5 + kStep[a] * static_cast<double>(t);
          ijk[a] = std::min(
              grid.dims_[a] - 1,
              static_cast<std::int64_t>((u - std::floor(u)) * static_cast<double>(grid.dims_[a])));
        }
        const std::int64_t c = (ijk[2] * ny + ijk[1]) * nx + ijk[0];
        builder.cell_blocks(c % nx, (c / nx) % ny, c / (nx * ny), blocks);
        const bool tree = blocks.empty() || blocks.back() - blocks.front() > UINT16_MAX;
        entries[static_cast<std::size_t>(t)] = tree ? 0 : blocks.size();
      }
    });
    double sum = 0.0;
    for (const std::size_t e : entries) sum += static_cast<double>(e);
    // A cell: its record, its octant floors and its two-byte entries.
    return static_cast<double>(total + 1) * sizeof(CandidateGrid::Cell) +
           static_cast<double>(total) *
               (sizeof(std::uint64_t) + 2.0 * sum / static_cast<double>(n));
  }

  static CandidateGrid build(const SphereIndex& index, const internal::Kernels& kernels,
                             const GridOptions& options, double cell) {
    CandidateGrid grid = frame(index, options, cell);
    const Builder builder(index, kernels, grid.origin_, cell, grid.dims_);
    const std::int64_t nx = grid.dims_[0], ny = grid.dims_[1], nz = grid.dims_[2];
    // Per row of cells along x, lists built in parallel (rows, not z-slabs: a thin set has few
    // slabs, too few to balance the threads), the cells in place with row-relative entries, then
    // the rows' entries moved into place and the cells' offsets shifted, in parallel too.
    const auto rows = static_cast<std::size_t>(ny * nz);
    std::vector<std::vector<std::uint16_t>> row_entries(rows);
    grid.cells_.resize(static_cast<std::size_t>(nx * ny * nz) + 1);
    grid.floors_.assign(static_cast<std::size_t>(nx * ny * nz), 0);
    grid.floor_unit_ = static_cast<float>(cell / CandidateGrid::kFloorSteps);
    const double unit = grid.floor_unit_;
    // Absolute slack of the floors: the lookup's float rounding at the grid's coordinates.
    double reach = cell;
    for (int a = 0; a < 3; ++a) {
      reach = std::max(reach, std::abs(static_cast<double>(grid.origin_[a])) +
                                  static_cast<double>(grid.dims_[a]) * cell);
    }
    const double slack = 1e-6 * reach;
    // Outside the grid: at least the smallest gap between the centres' bounds and a face.
    float low[3], high[3];
    centre_bounds(index, low, high);
    double gap = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      const double lo = low[a], hi = high[a];
      gap = std::min({gap, lo - grid.origin_[a],
                      grid.origin_[a] + static_cast<double>(grid.dims_[a]) * cell - hi});
    }
    grid.outside_floor_ = static_cast<float>(std::max(0.0, gap * (1.0 - 1e-5) - slack));
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, ny * nz), [&](const auto& range) {
      std::vector<std::uint32_t> blocks;
      for (std::int64_t row = range.begin(); row != range.end(); ++row) {
        const std::int64_t iy = row % ny, iz = row / ny;
        auto& entries = row_entries[static_cast<std::size_t>(row)];
        for (std::int64_t ix = 0; ix < nx; ++ix) {
          builder.cell_blocks(ix, iy, iz, blocks);
          CandidateGrid::Cell& cellrec = grid.cells_[static_cast<std::size_t>(row * nx + ix)];
          cellrec.first = static_cast<std::uint32_t>(entries.size());  // row-relative for now
          if (blocks.empty() || blocks.back() - blocks.front() > UINT16_MAX) {
            cellrec.base = CandidateGrid::kTree;
          } else {
            cellrec.base = blocks.front();
            for (const std::uint32_t b : blocks)
              entries.push_back(static_cast<std::uint16_t>(b - cellrec.base));
            const double lo[3] = {grid.origin_[0] + static_cast<double>(ix) * cell,
                                  grid.origin_[1] + static_cast<double>(iy) * cell,
                                  grid.origin_[2] + static_cast<double>(iz) * cell};
            grid.floors_[static_cast<std::size_t>(row * nx + ix)] =
                octant_floors(index, kernels, blocks, lo, cell, slack, unit);
          }
        }
      }
    });
    // Each row's first entry: the entries of the rows before it.
    std::vector<std::size_t> row_first(rows + 1, 0);
    for (std::size_t r = 0; r < rows; ++r) row_first[r + 1] = row_first[r] + row_entries[r].size();
    const std::size_t total = row_first[rows];
    if (total > UINT32_MAX) throw InputError("candidate grid: too many entries");
    grid.entries_.resize(total);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows), [&](const auto& range) {
      for (std::size_t r = range.begin(); r != range.end(); ++r) {
        const auto offset = static_cast<std::uint32_t>(row_first[r]);
        CandidateGrid::Cell* cells = grid.cells_.data() + r * static_cast<std::size_t>(nx);
        for (std::int64_t ix = 0; ix < nx; ++ix) cells[ix].first += offset;
        std::copy(row_entries[r].begin(), row_entries[r].end(),
                  grid.entries_.begin() + static_cast<std::ptrdiff_t>(row_first[r]));
        std::vector<std::uint16_t>().swap(row_entries[r]);
      }
    });
    grid.cells_.back() = {static_cast<std::uint32_t>(total), CandidateGrid::kTree};
    return grid;
  }
};

void defer_blocks_to_tree(CandidateGrid& grid, std::span<const std::uint32_t> blocks) {
  CandidateGridBuilder::defer(grid, blocks);
}

CandidateGrid build_candidate_grid(const SphereIndex& index, const GridOptions& options,
                                   std::size_t tree_bytes) {
  return build_candidate_grid(index, options, tree_bytes, internal::kernels());
}

CandidateGrid build_candidate_grid(const SphereIndex& index, const GridOptions& options,
                                   std::size_t tree_bytes, const internal::Kernels& kernels) {
  if (index.empty()) return {};
  require_finite(options.margin, "grid margin");
  if (options.margin < 0.0) throw InputError("grid margin: expected >= 0");
  require_positive(options.bytes_per_sphere, "grid bytes per sphere");
  require_finite(options.small_set_bytes, "grid small-set bytes");
  require_finite(options.small_set_bytes_per_sphere, "grid small-set bytes per sphere");
  if (options.small_set_bytes < 0.0 || options.small_set_bytes_per_sphere < 0.0)
    throw InputError("grid small-set budget: expected >= 0");
  const SphereSet& s = index.spheres();
  float low[3], high[3];
  centre_bounds(index, low, high);
  double volume = 1.0, extent[3];  // extent: the grid's span along each axis (m), as frame() has
  for (int a = 0; a < 3; ++a) {
    const double lo = low[a], hi = high[a];
    extent[a] = hi - lo + 2.0 * options.margin;
    volume *= extent[a] + 1e-3;
  }
  // First guess: 8 bytes of cell record and about 12 two-byte entries a cell; then grow the cells
  // until the measured size fits the budget.
  const double budget = options.budget_bytes(s.size()) - static_cast<double>(tree_bytes);
  if (budget < 64.0) return {};  // no room: the tree answers alone
  double cell = std::cbrt(volume / std::max(1.0, budget / 32.0));
  // Size the cells on estimates from a sample of cells (cheap), aiming a little below the budget
  // so that the one full build fits despite the sample's error. The bytes fall more slowly than
  // cell^-3 near surfaces (the cells list more blocks as they grow) and jump where a dimension of
  // the grid changes by one cell (a thin set spans few cells), so: secant steps in log-log (the
  // exponent measured between the last two estimates, cell^-3 at first) until the target is
  // bracketed, then safeguarded interpolation inside the bracket; without a cell size that lands
  // near the target, the smallest that fits.
  const std::int64_t samples = std::max<std::int64_t>(16, options.sizing_samples);
  const double target = kSizingTarget * budget;
  double exponent = 3.0;  // bytes ~ cell^-exponent
  double last_cell = 0.0, last_bytes = 0.0;
  double fine = 0.0, fine_bytes = 0.0;      // largest cell estimated over the target
  double coarse = 0.0, coarse_bytes = 0.0;  // smallest cell estimated under it
  std::int64_t fine_dims[3] = {0, 0, 0}, coarse_dims[3] = {0, 0, 0};
  bool settled = false;
  const auto cells = [](const CandidateGrid& frame) {
    return static_cast<double>(frame.dims()[0] * frame.dims()[1] * frame.dims()[2]);
  };
  // Small grids: a full build costs less than the sample (whose lattice points are not shared).
  const bool sampled = cells(CandidateGridBuilder::frame(index, options, cell)) >
                       32.0 * static_cast<double>(samples);
  {
    for (int step = 0; sampled && step < kSizingSteps; ++step) {
      const CandidateGrid frame = CandidateGridBuilder::frame(index, options, cell);
      const double estimate = CandidateGridBuilder::estimate_bytes(index, kernels, frame, samples);
      settled = std::abs(estimate / target - 1.0) < kSizingTolerance;
      if (settled) break;
      if (last_cell > 0.0 && std::abs(std::log(cell / last_cell)) > 1e-3) {
        exponent =
            std::clamp(-std::log(estimate / last_bytes) / std::log(cell / last_cell), 1.0, 4.0);
      }
      last_cell = cell;
      last_bytes = estimate;
      if (estimate > target && cell > fine) {
        fine = cell;
        fine_bytes = estimate;
        std::copy_n(frame.dims(), 3, fine_dims);
      } else if (estimate < target && (coarse == 0.0 || cell < coarse)) {
        coarse = cell;
        coarse_bytes = estimate;
        std::copy_n(frame.dims(), 3, coarse_dims);
      }
      if (fine > 0.0 && coarse > 0.0) {
        if (coarse / fine < 1.001) break;  // a jump across the target: take the side that fits
        // Where the grid loses a layer along an axis of few cells inside the bracket (the
        // smallest cell with coarse's count along it), the size jumps by more than the tolerance:
        // try that cell first.
        double jump = 0.0;
        std::int64_t layers = std::numeric_limits<std::int64_t>::max();
        for (int a = 0; a < 3; ++a) {
          if (fine_dims[a] <= coarse_dims[a] || coarse_dims[a] >= layers ||
              1.0 / static_cast<double>(coarse_dims[a]) < 2.0 * kSizingTolerance)
            continue;
          const double at = extent[a] / static_cast<double>(coarse_dims[a]) * (1.0 + 1e-9);
          if (at > fine && at <= coarse * (1.0 + 1e-6)) {
            jump = at;
            layers = coarse_dims[a];
          }
        }
        if (jump > 0.0 && coarse / jump > 1.001) {
          cell = jump;
          continue;
        }
        double upper = coarse, upper_bytes = coarse_bytes;
        if (jump > 0.0) {
          // coarse sits on the jump: the size just below it, scaled by the cell counts.
          const double below = jump / (1.0 + 1e-6);
          upper_bytes = coarse_bytes * cells(CandidateGridBuilder::frame(index, options, below)) /
                        cells(CandidateGridBuilder::frame(index, options, coarse));
          if (upper_bytes > target) break;  // no cell lands near the target: take coarse
          upper = below;
        }
        // Log-log interpolation, kept off the bracket's ends so that it shrinks every step.
        const double t = std::clamp(
            std::log(fine_bytes / target) / std::log(fine_bytes / upper_bytes), 0.15, 0.85);
        cell = fine * std::pow(upper / fine, t);
      } else {
        cell *= std::pow(estimate / target, 1.0 / exponent);
      }
    }
    // Not settled near the target (a jump across it, or out of steps): the smallest that fit.
    if (!settled && coarse > 0.0) cell = coarse;
  }
  // The full build; should it exceed the budget (the estimate off by more than the margin, or no
  // estimate), corrected by the measured excess.
  for (int attempt = 1;; ++attempt) {
    CandidateGrid grid = CandidateGridBuilder::build(index, kernels, options, cell);
    CandidateGridBuilder::count_builds(grid, attempt);
    const double bytes = static_cast<double>(grid.memory_bytes());
    if (bytes <= budget || attempt == 6) return grid;
    // After a sampled sizing, once by the measured exponent to the target; otherwise (and then)
    // by cell^-3 to the budget, 2 % more.
    if (sampled && attempt == 1) {
      cell *= std::pow(bytes / target, 1.0 / exponent);
    } else {
      cell *= std::cbrt(bytes / budget) * 1.02;
    }
  }
}

}  // namespace sphereguard
