// The candidate grid against brute force: every cell must list the block of the true nearest centre
// of every point inside it, and the grid search must return the brute-force nearest distance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "sphereguard/core/error.hpp"
#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/spheres/sphere_index.hpp"
#include "sphereguard/spherize/spherize.hpp"
#include "spheres/grid_search.hpp"
#include "support/brute_force.hpp"

namespace sphereguard {
namespace {

// Squared distance from p (m, W) to the nearest centre, and its index (double, first of ties).
std::pair<double, std::size_t> brute_nearest(const SphereSet& s, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  std::size_t arg = 0;
  for (std::size_t j = 0; j < s.size(); ++j) {
    const double d2 = (s.center(j) - p).squaredNorm();
    if (d2 < best) {
      best = d2;
      arg = j;
    }
  }
  return {best, arg};
}

// Random points in the grid's box (a few just outside it too).
Vec3 random_point_in_grid(const CandidateGrid& grid, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.02, 1.02);
  Vec3 p;
  for (int a = 0; a < 3; ++a)
    p[a] = grid.origin()[a] + u(rng) * static_cast<double>(grid.dims()[a]) * grid.cell_size();
  return p;
}

// Checks `points` random points: listed blocks and the search's distance, against brute force.
void expect_grid_exact(const SphereIndex& index, std::mt19937& rng, int points) {
  const CandidateGrid& grid = index.grid();
  ASSERT_FALSE(grid.empty());
  const SphereSet& s = index.spheres();
  int inside = 0;
  for (int t = 0; t < points; ++t) {
    const Vec3 p = random_point_in_grid(grid, rng);
    const float pf[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                         static_cast<float>(p.z())};
    float best2 = std::numeric_limits<float>::infinity();
    std::int32_t witness = -1;
    const bool answered = internal::grid_nearest_centre(index, pf, best2, witness);
    const std::int64_t c = grid.cell_of(pf);
    if (c < 0) {
      EXPECT_FALSE(answered);
      continue;
    }
    if (grid.cell(c).base == CandidateGrid::kTree) {
      EXPECT_FALSE(answered);
      continue;
    }
    ++inside;
    ASSERT_TRUE(answered);
    const Vec3 q = s.origin() + Vec3(pf[0], pf[1], pf[2]);  // the grid works in the set's frame I
    const auto [d2, nearest] = brute_nearest(s, q);
    // The true nearest centre's block is listed (or a tie of equal distance is found instead).
    const std::uint32_t block = static_cast<std::uint32_t>(nearest) / CandidateGrid::kBlock;
    const std::uint16_t* first = grid.entries() + grid.cell(c).first;
    const bool listed =
        std::find(first, first + grid.count(c),
                  static_cast<std::uint16_t>(block - grid.cell(c).base)) != first + grid.count(c);
    ASSERT_GE(witness, 0);
    const double found2 = (s.center(static_cast<std::size_t>(witness)) - q).squaredNorm();
    EXPECT_TRUE(listed || found2 <= d2 * (1 + 1e-6)) << "point " << q.transpose();
    EXPECT_NEAR(std::sqrt(found2), std::sqrt(d2), 1e-6) << "point " << q.transpose();
  }
  EXPECT_GT(inside, points / 2);
}

TEST(CandidateGrid, PlaneSetsMatchBruteForce) {
  std::mt19937 rng(3);
  for (const std::size_t n : {1u, 9u, 100u, 3001u}) {
    SCOPED_TRACE(n);
    const SphereIndex index(testing::random_plane_set(rng, n, 0.02));
    // Below a few dozen spheres the tree's single node uses the whole memory budget: no grid.
    if (n < 20) {
      EXPECT_TRUE(index.grid().empty());
      continue;
    }
    expect_grid_exact(index, rng, 3000);
  }
}

TEST(CandidateGrid, GeoreferencedSetMatchesBruteForce) {
  // At UTM coordinates, stored about a nearby origin: the grid lives in the set's frame I.
  std::mt19937 rng(8);
  const Vec3 utm(512345.6, 6012345.7, 45.2);
  const SphereSet near = testing::random_plane_set(rng, 3001, 0.02);
  const SphereIndex index(testing::translated(near, utm, Vec3(utm.array().round())));
  expect_grid_exact(index, rng, 3000);
}

TEST(CandidateGrid, CubeSetsAndCoincidentCentresMatchBruteForce) {
  std::mt19937 rng(4);
  const SphereIndex cube(testing::random_cube_set(rng, 2000, 0.01, 1.0));
  expect_grid_exact(cube, rng, 3000);
  SphereSet same(0.02);
  for (int i = 0; i < 40; ++i) same.add(Vec3(0.1, -0.2, 0.3));
  same.add(Vec3(0.5, 0.5, 0.5));
  const SphereIndex coincident(std::move(same));
  expect_grid_exact(coincident, rng, 2000);
}

// The smallest squared distance from pf (frame I) to a centre of the first `length` blocks
// of `list` (m^2), summed in double (independent of the kernel's float steps).
double listed_nearest(const SphereSet& s, const internal::GridCellList& list, std::uint32_t length,
                      const float* pf) {
  double best = std::numeric_limits<double>::infinity();
  for (std::uint32_t k = 0; k < length; ++k) {
    const std::size_t first = (list.base + list.entries[k]) * std::size_t{CandidateGrid::kBlock};
    for (std::size_t j = first; j < std::min(s.size(), first + CandidateGrid::kBlock); ++j) {
      const double dx = double(s.x()[j]) - pf[0], dy = double(s.y()[j]) - pf[1],
                   dz = double(s.z()[j]) - pf[2];
      best = std::min(best, dx * dx + dy * dy + dz * dz);
    }
  }
  return best;
}

// The witness a one-block-a-step scan of the first `length` entries of `list` names (float
// squares as the scalar kernel computes them): of the centres at the smallest square, the lowest
// lane of its block, then the first entry; the set's short last block after, where strictly nearer.
std::int64_t one_block_witness(const SphereSet& s, const internal::GridCellList& list,
                               std::uint32_t length, const float* pf) {
  float best = std::numeric_limits<float>::infinity(), tail = best;
  std::int64_t arg = -1, tail_arg = -1;
  for (std::uint32_t lane = 0; lane < CandidateGrid::kBlock; ++lane) {
    for (std::uint32_t k = 0; k < length; ++k) {
      const std::size_t first = (list.base + list.entries[k]) * std::size_t{CandidateGrid::kBlock};
      const bool short_block = first + CandidateGrid::kBlock > s.size();
      const std::size_t j = first + lane;
      if (j >= s.size()) continue;
      const float dx = s.x()[j] - pf[0], dy = s.y()[j] - pf[1], dz = s.z()[j] - pf[2];
      const float d2 = dx * dx + dy * dy + dz * dz;
      float& b = short_block ? tail : best;
      std::int64_t& a = short_block ? tail_arg : arg;
      if (d2 < b || (short_block && d2 == b && static_cast<std::int64_t>(j) < a)) {
        b = d2;
        a = static_cast<std::int64_t>(j);
      }
    }
  }
  return tail < best ? tail_arg : arg;
}

TEST(CandidateGrid, ScanOfEveryListLengthFindsTheListedNearest) {
  // The scan takes two blocks a step: lists of every length (odd and even, the set's short last
  // block among them: 3001 spheres) must give the nearest listed centre, to float rounding. The
  // prefixes of each cell's list serve as the lists.
  std::mt19937 rng(12);
  // Every centre three times as well: ties at the minimum, where the witness must be the one that
  // a one-block-a-step scan names (callers' results depend on it).
  SphereSet tripled(0.02);
  const SphereSet once = testing::random_plane_set(rng, 1001, 0.02);
  for (std::size_t j = 0; j < once.size(); ++j)
    for (int copy = 0; copy < 3; ++copy) tripled.add(once.center(j));
  const SphereIndex plain(testing::random_plane_set(rng, 3001, 0.02)), triple(tripled);
  int ties = 0;
  for (const SphereIndex* which : {&plain, &triple}) {
    const SphereIndex& index = *which;
    const CandidateGrid& grid = index.grid();
    const SphereSet& s = index.spheres();
    ASSERT_FALSE(grid.empty());
    ASSERT_NE(s.size() % CandidateGrid::kBlock, 0u);
    int checked = 0, short_block = 0, last_matters = 0;
    for (int t = 0; t < 600; ++t) {
      const Vec3 p = random_point_in_grid(grid, rng) - s.origin();
      const float pf[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                           static_cast<float>(p.z())};
      const internal::GridCellList full = internal::grid_cell_list(grid, pf);
      if (full.answers < 0) continue;
      for (std::uint32_t length = 0; length <= full.count; ++length) {
        internal::GridCellList list = full;
        list.count = length;
        float best2 = std::numeric_limits<float>::infinity();
        std::int32_t witness = -1;
        ASSERT_EQ(internal::grid_scan_nearest(index, list, pf, best2, witness), full.answers > 0);
        const double want2 = listed_nearest(s, list, length, pf);
        ++checked;
        if (length == 0) {
          EXPECT_EQ(witness, -1);
          continue;
        }
        short_block +=
            (list.base + list.entries[length - 1] + 1) * CandidateGrid::kBlock > s.size();
        ASSERT_GE(witness, 0);
        // The witness is listed and as near as the listed nearest (a tie within float rounding may
        // pick another centre).
        const double dx = double(s.x()[witness]) - pf[0], dy = double(s.y()[witness]) - pf[1],
                     dz = double(s.z()[witness]) - pf[2];
        const double got2 = dx * dx + dy * dy + dz * dz;
        EXPECT_NEAR(got2, want2, 1e-6 * want2 + 1e-12) << "length " << length;
        EXPECT_NEAR(best2, want2, 1e-6 * want2 + 1e-12) << "length " << length;
        EXPECT_EQ(witness, one_block_witness(s, list, length, pf)) << "length " << length;
        ties += which == &triple;
        const std::uint32_t block = static_cast<std::uint32_t>(witness) / CandidateGrid::kBlock;
        EXPECT_NE(std::find(list.entries, list.entries + length,
                            static_cast<std::uint16_t>(block - list.base)),
                  list.entries + length);
        // Negative control: a scan that drops the list's last block (the kernel on one entry fewer)
        // fails the check above wherever that block holds the only nearest centre.
        internal::GridCellList shorter = list;
        --shorter.count;
        float wrong2 = std::numeric_limits<float>::infinity();
        std::int32_t wrong = -1;
        internal::grid_scan_nearest(index, shorter, pf, wrong2, wrong);
        last_matters += std::abs(wrong2 - want2) > 1e-6 * want2 + 1e-12;
      }
    }
    EXPECT_GT(checked, 2000);
    EXPECT_GT(short_block, 0);
    EXPECT_GT(last_matters, 100);
  }
  EXPECT_GT(ties, 1000);
}

TEST(CandidateGrid, DefaultBridgeMatchesBruteForceAndFitsTheBudget) {
  std::mt19937 rng(5);
  const SphereIndex index(spherize(default_bridge_structure(), {}).spheres);
  expect_grid_exact(index, rng, 8000);
  const double per_sphere =
      static_cast<double>(index.memory_bytes()) / static_cast<double>(index.spheres().size());
  EXPECT_LE(per_sphere, 8.0);
  EXPECT_GT(index.grid().memory_bytes(), 0u);
}

TEST(CandidateGrid, SmallSetsGetTheBudgetFloorAndTheSameAnswers) {
  // The rule: off by default (8 bytes a sphere at every size); with a floor of 256 KiB, 8 bytes a
  // sphere for large sets and the floor, at most 64 bytes a sphere, for small ones.
  const GridOptions off;
  EXPECT_DOUBLE_EQ(off.budget_bytes(10000), 80000.0);
  EXPECT_DOUBLE_EQ(off.budget_bytes(100), 800.0);
  GridOptions options;
  options.small_set_bytes = 256.0 * 1024.0;
  EXPECT_DOUBLE_EQ(options.budget_bytes(1000000), 8.0e6);
  EXPECT_DOUBLE_EQ(options.budget_bytes(10000), 256.0 * 1024.0);
  EXPECT_DOUBLE_EQ(options.budget_bytes(100), 6400.0);
  // A small set: the floor gives finer cells than 8 bytes a sphere, within its budget, and the
  // nearest centres (witness and squared distance) of both grids agree point for point.
  std::mt19937 rng(41);
  const SphereSet set = testing::random_plane_set(rng, 3000, 0.02);
  const SphereIndex fine(set, options), coarse(set, off);
  EXPECT_LT(fine.grid().cell_size(), 0.8 * coarse.grid().cell_size());
  EXPECT_LE(static_cast<double>(fine.memory_bytes()), options.budget_bytes(set.size()));
  EXPECT_LE(static_cast<double>(coarse.memory_bytes()), off.budget_bytes(set.size()));
  expect_grid_exact(fine, rng, 3000);
  int answered = 0;
  for (int t = 0; t < 3000; ++t) {
    const Vec3 p = random_point_in_grid(coarse.grid(), rng);
    const float pf[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                         static_cast<float>(p.z())};
    float fine2 = std::numeric_limits<float>::infinity(), coarse2 = fine2;
    std::int32_t fine_witness = -1, coarse_witness = -1;
    if (!internal::grid_nearest_centre(fine, pf, fine2, fine_witness)) continue;
    if (!internal::grid_nearest_centre(coarse, pf, coarse2, coarse_witness)) continue;
    ++answered;
    EXPECT_EQ(fine_witness, coarse_witness) << "point " << t;
    EXPECT_EQ(fine2, coarse2) << "point " << t;
  }
  EXPECT_GT(answered, 2000);
  // Bad floors are refused where the grid is built.
  GridOptions bad = options;
  bad.small_set_bytes = -1.0;
  EXPECT_THROW(SphereIndex(set, bad), InputError);
  bad = options;
  bad.small_set_bytes_per_sphere = std::nan("");
  EXPECT_THROW(SphereIndex(set, bad), InputError);
}

TEST(CandidateGrid, SampledSizingFitsTheBudgetAndMatchesBruteForce) {
  // 32 samples: grids of more than 1024 cells are sized on the sampled estimate first.
  std::mt19937 rng(6);
  const SphereSet set = testing::random_plane_set(rng, 20000, 0.02);
  GridOptions sampled;
  sampled.sizing_samples = 32;
  const SphereIndex index(set, sampled);
  const CandidateGrid& grid = index.grid();
  ASSERT_GT(grid.cell_count(), 32u * 32u);
  expect_grid_exact(index, rng, 4000);
  EXPECT_LE(static_cast<double>(index.memory_bytes()) / static_cast<double>(set.size()), 8.0);
  // The sampled sizing lands near the exact one: cells within 15 % of the exhaustive sizing's.
  const SphereIndex exact(set);
  EXPECT_NEAR(grid.cell_size(), exact.grid().cell_size(), 0.15 * exact.grid().cell_size());
}

// True when every listed cell's entries strictly ascend (the builder sorts each cell's blocks).
bool entries_ascend(const CandidateGrid& grid) {
  for (std::size_t c = 0; c < grid.cell_count(); ++c) {
    const auto i = static_cast<std::int64_t>(c);
    if (grid.cell(i).base == CandidateGrid::kTree) continue;
    const std::uint16_t* first = grid.entries() + grid.cell(i).first;
    if (std::adjacent_find(first, first + grid.count(i), std::greater_equal<>()) !=
        first + grid.count(i))
      return false;
  }
  return true;
}

TEST(CandidateGrid, CellEntriesAscend) {
  std::mt19937 rng(12);
  const SphereIndex plane(testing::random_plane_set(rng, 20000, 0.02));
  const SphereIndex bridge(spherize(default_bridge_structure(), {}).spheres);
  for (const SphereIndex* index : {&plane, &bridge}) {
    const CandidateGrid& grid = index->grid();
    ASSERT_GT(grid.entry_count(), 1000u);
    EXPECT_TRUE(entries_ascend(grid));
    // Negative control: one cell's two entries swapped are caught.
    CandidateGrid swapped = grid;
    for (std::size_t c = 0; c < swapped.cell_count(); ++c) {
      const auto i = static_cast<std::int64_t>(c);
      if (swapped.cell(i).base == CandidateGrid::kTree || swapped.count(i) < 2) continue;
      auto* first = const_cast<std::uint16_t*>(swapped.entries()) + swapped.cell(i).first;
      std::swap(first[0], first[1]);
      break;
    }
    EXPECT_FALSE(entries_ascend(swapped));
  }
}

TEST(CandidateGrid, SampledSizingBuildsOnce) {
  // A row of thin plates (as the scaling benchmarks use): the grid spans few cells across them, so
  // its size jumps where that count changes. 256 samples: grids of more than 8192 cells are sized
  // on the estimate; it must land within the budget on the first full build.
  Structure structure;
  for (int i = 0; i < 40; ++i) {
    PlateSpec plate;
    plate.name = "plate" + std::to_string(i);
    plate.center = Vec3(2.5 * (i % 8), 2.5 * (i / 8), 0.0);
    plate.size_x = plate.size_y = 2.0;
    plate.thickness = 0.01;
    add_plate(structure, plate);
  }
  const SphereSet set = spherize(structure, {}).spheres;
  GridOptions sampled;
  sampled.sizing_samples = 256;
  const SphereIndex index(set, sampled);
  const CandidateGrid& grid = index.grid();
  ASSERT_GT(grid.cell_count(), 32u * 256u);
  EXPECT_EQ(grid.builds(), 1);
  const double per_sphere =
      static_cast<double>(index.memory_bytes()) / static_cast<double>(set.size());
  EXPECT_LE(per_sphere, 8.0);
  // Not far below it either (the cells stay small): at least 80 % of the budget.
  EXPECT_GT(per_sphere, 0.8 * 8.0);
  std::mt19937 rng(12);
  expect_grid_exact(index, rng, 300);
  // A random cube set, whose size falls smoothly with the cell size (128 samples, for grids of
  // more than 4096 cells): also one build.
  const SphereSet plane = testing::random_cube_set(rng, 60000, 0.01, 1.0);
  GridOptions fewer;
  fewer.sizing_samples = 128;
  const SphereIndex smooth(plane, fewer);
  ASSERT_GT(smooth.grid().cell_count(), 32u * 128u);
  EXPECT_EQ(smooth.grid().builds(), 1);
  EXPECT_LE(static_cast<double>(smooth.memory_bytes()) / static_cast<double>(plane.size()), 8.0);
  expect_grid_exact(smooth, rng, 300);
  // No grid, no build.
  GridOptions off;
  off.enabled = false;
  EXPECT_EQ(SphereIndex(set, off).grid().builds(), 0);
}

// Every point of a cell's octant is at least the octant's clearance floor from every centre
// (double, against brute force); returns how many sampled points had a positive floor.
int expect_floors_bound(const SphereIndex& index, std::mt19937& rng, int points) {
  const CandidateGrid& grid = index.grid();
  const SphereSet& s = index.spheres();
  int positive = 0;
  for (int t = 0; t < points; ++t) {
    const Vec3 p = random_point_in_grid(grid, rng);
    const float pf[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                         static_cast<float>(p.z())};
    unsigned octant = 0;
    const std::int64_t c = grid.cell_of(pf, octant);
    const Vec3 q = s.origin() + Vec3(pf[0], pf[1], pf[2]);
    const double nearest = std::sqrt(brute_nearest(s, q).first);
    if (c < 0) {
      EXPECT_LE(grid.outside_floor(), nearest) << "point " << q.transpose() << " outside";
      continue;
    }
    const double floor = grid.clearance_floor(c, octant);
    if (grid.cell(c).base == CandidateGrid::kTree) {
      EXPECT_EQ(floor, 0.0);
    }
    EXPECT_LE(floor, nearest) << "point " << q.transpose() << " cell " << c;
    // Tight enough to matter: within an octant's diagonal (and a floor unit) of the point's
    // distance, unless saturated.
    if (floor < (CandidateGrid::kFloorMax - 0.5) * grid.floor_unit() &&
        grid.cell(c).base != CandidateGrid::kTree) {
      EXPECT_GE(floor, nearest - 0.5 * std::sqrt(3.0) * grid.cell_size() - grid.floor_unit());
    }
    positive += floor > 0.0;
  }
  return positive;
}

TEST(CandidateGrid, ClearanceFloorsBoundTheNearestCentre) {
  std::mt19937 rng(9);
  const SphereIndex plane(testing::random_plane_set(rng, 3001, 0.02));
  EXPECT_GT(expect_floors_bound(plane, rng, 4000), 1000);
  // Outside the grid: about the margin (0.6 m), less the lookup's rounding.
  EXPECT_GT(plane.grid().outside_floor(), 0.59f);
  EXPECT_LE(plane.grid().outside_floor(), 0.6f);
  const SphereIndex cube(testing::random_cube_set(rng, 2000, 0.01, 1.0));
  EXPECT_GT(expect_floors_bound(cube, rng, 3000), 500);
  const Vec3 utm(512345.6, 6012345.7, 45.2);
  const SphereIndex georeferenced(testing::translated(testing::random_plane_set(rng, 3001, 0.02),
                                                      utm, Vec3(utm.array().round())));
  EXPECT_GT(expect_floors_bound(georeferenced, rng, 4000), 1000);
}

// grid_floor_misses on blocks of 8 random points (some on cell and octant boundaries, some
// outside the grid) against cell_of and clearance_floor one point at a time; returns how many
// lanes the floors cleared.
int expect_floor_misses_exact(const SphereIndex& index, std::mt19937& rng, int blocks) {
  const CandidateGrid& grid = index.grid();
  std::uniform_real_distribution<float> reach(0.0f, 0.5f);
  std::uniform_int_distribution<int> wanted_bits(0, 255);
  int cleared = 0;
  for (int t = 0; t < blocks; ++t) {
    alignas(32) float xyz[3][8];
    for (int l = 0; l < 8; ++l) {
      Vec3 p = random_point_in_grid(grid, rng);
      if (l % 4 == 1) {  // on a cell boundary along x, on an octant boundary along y
        p.x() = grid.origin()[0] +
                std::round((p.x() - grid.origin()[0]) / grid.cell_size()) * grid.cell_size();
        p.y() =
            grid.origin()[1] +
            (std::floor((p.y() - grid.origin()[1]) / grid.cell_size()) + 0.5) * grid.cell_size();
      }
      for (int a = 0; a < 3; ++a) xyz[a][l] = static_cast<float>(p[a]);
    }
    const float limit = reach(rng);
    const std::uint32_t steps = grid.floor_steps_reaching(limit);
    const auto wanted = static_cast<unsigned>(wanted_bits(rng));
    const unsigned misses =
        internal::grid_floor_misses(grid, xyz[0], xyz[1], xyz[2], steps, wanted);
    for (int l = 0; l < 8; ++l) {
      const float p[3] = {xyz[0][l], xyz[1][l], xyz[2][l]};
      unsigned octant = 0;
      const std::int64_t c = grid.cell_of(p, octant);
      const bool clear = c >= 0 && grid.clearance_floor(c, octant) >= limit;
      const bool want = (wanted >> l & 1u) != 0;
      EXPECT_EQ((misses >> l & 1u) != 0, want && !clear) << "block " << t << " lane " << l;
      cleared += want && clear;
    }
  }
  return cleared;
}

TEST(CandidateGrid, FloorMissesOfEightLanesMatchTheCellLookup) {
  std::mt19937 rng(12);
  const SphereIndex plane(testing::random_plane_set(rng, 3001, 0.02));
  EXPECT_GT(expect_floor_misses_exact(plane, rng, 600), 300);
  const SphereIndex cube(testing::random_cube_set(rng, 2000, 0.01, 1.0));
  EXPECT_GT(expect_floor_misses_exact(cube, rng, 600), 100);
  const Vec3 utm(512345.6, 6012345.7, 45.2);
  const SphereIndex georeferenced(testing::translated(testing::random_plane_set(rng, 3001, 0.02),
                                                      utm, Vec3(utm.array().round())));
  EXPECT_GT(expect_floor_misses_exact(georeferenced, rng, 600), 300);
  // floor_steps_reaching is the least count of floor units reaching the limit.
  const CandidateGrid& grid = plane.grid();
  for (float limit : {0.0f, 0.01f, grid.floor_unit(), 3.5f * grid.floor_unit(), 0.3f}) {
    const std::uint32_t steps = grid.floor_steps_reaching(limit);
    EXPECT_GE(static_cast<float>(steps) * grid.floor_unit(), limit);
    if (steps > 0) {
      EXPECT_LT(static_cast<float>(steps - 1) * grid.floor_unit(), limit);
    }
  }
  EXPECT_EQ(grid.floor_steps_reaching(1e9f), CandidateGrid::kFloorMax + 1);
}

TEST(CandidateGrid, NegativeControlFloorMissesOfAnUnreachableFloorOrNoLanes) {
  // No floor reaches kFloorMax + 1 units: every wanted lane is a miss; no wanted lane, no miss;
  // outside the grid every wanted lane misses even with a zero reach.
  std::mt19937 rng(13);
  const SphereIndex index(testing::random_plane_set(rng, 3001, 0.02));
  const CandidateGrid& grid = index.grid();
  alignas(32) float xyz[3][8];
  for (int l = 0; l < 8; ++l) {
    const Vec3 p = random_point_in_grid(grid, rng);
    for (int a = 0; a < 3; ++a) xyz[a][l] = static_cast<float>(p[a]);
  }
  EXPECT_EQ(internal::grid_floor_misses(grid, xyz[0], xyz[1], xyz[2], CandidateGrid::kFloorMax + 1,
                                        0xffu),
            0xffu);
  EXPECT_EQ(internal::grid_floor_misses(grid, xyz[0], xyz[1], xyz[2], 0, 0u), 0u);
  for (int l = 0; l < 8; ++l) xyz[0][l] = grid.origin()[0] - 1.0f - static_cast<float>(l);
  xyz[0][3] = NAN;
  EXPECT_EQ(internal::grid_floor_misses(grid, xyz[0], xyz[1], xyz[2], 0, 0xa5u), 0xa5u);
  GridOptions off;
  off.enabled = false;
  const SphereIndex no_grid(testing::random_plane_set(rng, 500, 0.02), off);
  EXPECT_EQ(internal::grid_floor_misses(no_grid.grid(), xyz[0], xyz[1], xyz[2], 0, 0x3cu), 0x3cu);
}

TEST(CandidateGrid, DisabledOrEmptyMeansNoGrid) {
  std::mt19937 rng(6);
  GridOptions off;
  off.enabled = false;
  const SphereIndex index(testing::random_plane_set(rng, 500, 0.02), off);
  EXPECT_TRUE(index.grid().empty());
  const float p[3] = {0, 0, 0};
  float best2 = 1.0f;
  std::int32_t witness = -1;
  EXPECT_FALSE(internal::grid_nearest_centre(index, p, best2, witness));
  EXPECT_TRUE(SphereIndex(SphereSet(0.02)).grid().empty());
}

TEST(CandidateGrid, PointsOutsideTheGridAreLeftToTheTree) {
  std::mt19937 rng(7);
  const SphereIndex index(testing::random_plane_set(rng, 500, 0.02));
  const float far[3] = {100.0f, 0.0f, 0.0f};
  const float nan[3] = {NAN, 0.0f, 0.0f};
  float best2 = 1.0f;
  std::int32_t witness = -1;
  EXPECT_FALSE(internal::grid_nearest_centre(index, far, best2, witness));
  EXPECT_FALSE(internal::grid_nearest_centre(index, nan, best2, witness));
  EXPECT_EQ(witness, -1);
}

}  // namespace
}  // namespace sphereguard
