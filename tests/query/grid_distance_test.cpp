// distance's chunked search (every body's cell lookup, then every list scan, then every horizontal
// step and witness, query/query_kernels.cpp) against one-point searches of the same instruction
// set (the same witness, the same float square) and brute force, on randomized scenes: random
// rotations, offsets far from the world origin, set and body radii, 1 to 20 bodies a query (chunks
// of 8 and their remainders), bodies beyond the grid (the tree) included.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <random>
#include <string>
#include <vector>

#include "simd/kernels.hpp"
#include "sphereguard/query/queries.hpp"
#include "spheres/grid_search.hpp"
#include "support/brute_force.hpp"
#include "support/kernel_tables.hpp"

namespace sphereguard {
namespace {

// n bodies (a quarter points): half within 0.3 m of a random sphere, half anywhere in the set's
// bounds grown by 1.5 m (beyond the grid's margin too).
std::vector<QuerySphere> near_and_far_bodies(const SphereSet& set, std::mt19937& rng,
                                             std::size_t n) {
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (std::size_t j = 0; j < set.size(); ++j) {
    lo = lo.cwiseMin(set.center(j));
    hi = hi.cwiseMax(set.center(j));
  }
  std::uniform_int_distribution<std::size_t> pick(0, set.size() - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0), radius(0.0, 0.2);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<QuerySphere> bodies(n);
  for (std::size_t i = 0; i < n; ++i) {
    QuerySphere& b = bodies[i];
    b.radius = rng() % 4 == 0 ? 0.0 : radius(rng);
    if (rng() % 2 == 0) {
      b.center = set.center(pick(rng)) + 0.3 * u(rng) * Vec3(g(rng), g(rng), g(rng)).normalized();
    } else {
      for (int a = 0; a < 3; ++a) b.center[a] = lo[a] - 1.5 + u(rng) * (hi[a] - lo[a] + 3.0);
    }
  }
  return bodies;
}

// The body's centre in the index frame as the kernels take it, and its starting bound (m^2).
void one_point(const SphereIndex& index, const QuerySphere& b, double cutoff, float* p,
               float& start2) {
  const Vec3 d = b.center - index.spheres().origin();
  for (int a = 0; a < 3; ++a) p[a] = static_cast<float>(d[a]);
  const double limit = b.radius + index.radius() + cutoff;
  start2 = static_cast<float>(limit * limit);
}

TEST(GridDistance, ChunkedQueriesMatchOnePointSearchesAndBruteForce) {
  std::mt19937 rng(1601);
  const auto all = testing::available_kernels();
  struct Case {
    Vec3 at;
    bool near_origin;
  };
  int grid_bodies = 0, tree_bodies = 0, beyond = 0, long_queries = 0;
  for (const Case& k :
       {Case{Vec3(0.3, -0.2, 0.1), false}, Case{Vec3(512345.6, 6012345.7, 45.2), true},
        Case{Vec3(1e5, -2e5, 30.0), true}, Case{Vec3(2e3, 1e3, 0.0), false}}) {
    const Vec3 origin = k.near_origin ? Vec3(k.at.array().round()) : Vec3::Zero();
    const SphereIndex index(testing::turned_plane_set(rng, 2500, k.at, origin));
    const SphereSet& s = index.spheres();
    ASSERT_FALSE(index.grid().empty());
    const double tolerance = 1e-6 + index.rounding_allowance(3.0);
    for (int trial = 0; trial < 60; ++trial) {
      const std::size_t n = 1 + static_cast<std::size_t>(rng() % 20);
      long_queries += n > 8;
      const std::vector<QuerySphere> bodies = near_and_far_bodies(s, rng, n);
      const DistanceRequest request{trial % 3 == 0 ? 0.2 : 1.0};
      for (const internal::Kernels* kt : all) {
        const std::string isa(internal::isa_name(kt->isa));
        std::vector<SphereClearance> out(n);
        const double minimum = kt->distance_bodies(index, bodies, request, out);
        double want_minimum = request.cutoff;
        for (std::size_t i = 0; i < n; ++i) {
          const std::string where = isa + " trial " + std::to_string(trial) + " body " +
                                    std::to_string(i) + " of " + std::to_string(n);
          float p[3], best2 = 0.0f;
          one_point(index, bodies[i], request.cutoff, p, best2);
          std::int32_t witness = -1;
          kt->nearest_points(index, p, 3, 1, 1, &best2, &witness);
          const bool grid = internal::grid_cell_list(index.grid(), p).answers > 0;
          grid_bodies += grid;
          tree_bodies += !grid;
          // The grid answers as the one-point search (the same scan and witness rule); the tree
          // walk may start from the previous body's witness, so only the nearest distance is the
          // same there (a tie within float rounding may name another centre).
          if (grid) {
            EXPECT_EQ(out[i].witness, witness) << where;
          }
          ASSERT_EQ(out[i].witness < 0, witness < 0) << where;
          EXPECT_EQ(out[i].beyond_cutoff, witness < 0) << where;
          const double brute = testing::brute_clearance(s, bodies[i]);
          if (witness < 0) {
            ++beyond;
            EXPECT_EQ(out[i].clearance, request.cutoff) << where;
            EXPECT_GT(brute, request.cutoff - tolerance) << where;
            continue;
          }
          const Vec3 e = s.center(static_cast<std::size_t>(out[i].witness));
          const double clearance = (bodies[i].center - e).norm() - bodies[i].radius - s.radius();
          // (The kernels may fuse a product and a sum in double: the last bits may differ.)
          EXPECT_NEAR(out[i].clearance, clearance, 1e-12) << where;
          EXPECT_NEAR(out[i].clearance, brute, tolerance) << where;
          want_minimum = std::min(want_minimum, out[i].clearance);
        }
        EXPECT_EQ(minimum, want_minimum) << isa << " trial " << trial;
      }
    }
  }
  // Not vacuous: both paths, bodies beyond the cutoff and queries of more than one chunk.
  EXPECT_GT(grid_bodies, 2000);
  EXPECT_GT(tree_bodies, 500);
  EXPECT_GT(beyond, 100);
  EXPECT_GT(long_queries, 60);
}

// Of the listed copies of centre c (the spheres at c's coordinates in the blocks list[0..count)),
// the one the scan's tie rule names: the lowest lane of its block, then the first entry.
std::int32_t tie_rule_copy(const SphereSet& s, const internal::GridCellList& list, std::size_t c) {
  for (std::uint32_t lane = 0; lane < CandidateGrid::kBlock; ++lane) {
    for (std::uint32_t k = 0; k < list.count; ++k) {
      const std::size_t j =
          (list.base + list.entries[k]) * std::size_t{CandidateGrid::kBlock} + lane;
      if (j < s.size() && s.x()[j] == s.x()[c] && s.y()[j] == s.y()[c] && s.z()[j] == s.z()[c])
        return static_cast<std::int32_t>(j);
    }
  }
  return -1;
}

TEST(GridDistance, TiesOfEqualCentresNameTheSameCopyOnAnyIsa) {
  // Every centre three times (3000 spheres: no short block), so that the nearest centre has equal
  // copies with equal float squares in every instruction set: each ISA's distance and one-point
  // search must name the copy of the tie rule, wherever the copies sit in the blocks. Negative
  // control: that copy is often not the lowest listed index (a lowest-index rule would fail).
  std::mt19937 rng(1603);
  const SphereSet once =
      testing::turned_plane_set(rng, 1000, Vec3(12.0, -5.0, 3.0), Vec3(12.0, -5.0, 3.0));
  SphereSet tripled(once.radius(), once.origin());
  for (std::size_t j = 0; j < once.size(); ++j)
    for (int copy = 0; copy < 3; ++copy) tripled.add(once.center(j));
  const SphereIndex index(tripled);
  const SphereSet& s = index.spheres();
  ASSERT_EQ(s.size() % CandidateGrid::kBlock, 0u);
  const std::vector<QuerySphere> bodies = near_and_far_bodies(s, rng, 1500);
  int checked = 0, not_lowest = 0;
  for (const internal::Kernels* kt : testing::available_kernels()) {
    const std::string isa(internal::isa_name(kt->isa));
    std::vector<SphereClearance> out(bodies.size());
    kt->distance_bodies(index, bodies, {1.0}, out);
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      float p[3], best2 = 0.0f;
      one_point(index, bodies[i], 1.0, p, best2);
      const internal::GridCellList list = internal::grid_cell_list(index.grid(), p);
      if (list.answers <= 0 || out[i].witness < 0) continue;
      std::int32_t witness = -1;
      kt->nearest_points(index, p, 3, 1, 1, &best2, &witness);
      const std::int32_t want = tie_rule_copy(s, list, static_cast<std::size_t>(out[i].witness));
      const std::string where = isa + " body " + std::to_string(i);
      EXPECT_EQ(out[i].witness, want) << where;
      EXPECT_EQ(witness, want) << where;
      ++checked;
      std::int32_t lowest = -1;  // the lowest listed index of the copies
      for (std::uint32_t k = 0; k < list.count && lowest < 0; ++k) {
        for (std::uint32_t lane = 0; lane < CandidateGrid::kBlock && lowest < 0; ++lane) {
          const std::size_t j =
              (list.base + list.entries[k]) * std::size_t{CandidateGrid::kBlock} + lane;
          if (s.x()[j] == s.x()[want] && s.y()[j] == s.y()[want] && s.z()[j] == s.z()[want])
            lowest = static_cast<std::int32_t>(j);
        }
      }
      not_lowest += lowest != want;
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(not_lowest, 20);
}

TEST(GridDistance, NegativeControlAScanMissingABlockIsCaught) {
  // The comparison above is sharp: the scalar kernels' chunked query against the one-point scan of
  // the same cell list less its last entry (this file's scalar header kernel) disagrees on many
  // bodies, while the full list agrees on all of them.
  std::mt19937 rng(1602);
  const internal::Kernels* scalar = internal::kernels_for(internal::Isa::scalar);
  ASSERT_NE(scalar, nullptr);
  const SphereIndex index(
      testing::turned_plane_set(rng, 2500, Vec3(40.0, -3.0, 7.0), Vec3(40.0, -3.0, 7.0)));
  const std::vector<QuerySphere> bodies = near_and_far_bodies(index.spheres(), rng, 3000);
  std::vector<SphereClearance> out(bodies.size());
  scalar->distance_bodies(index, bodies, {1.0}, out);
  int compared = 0, same = 0, caught = 0;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    float p[3], start2 = 0.0f;
    one_point(index, bodies[i], 1.0, p, start2);
    const internal::GridCellList list = internal::grid_cell_list(index.grid(), p);
    if (list.answers <= 0 || list.count < 2) continue;
    ++compared;
    float full2 = start2, short2 = start2;
    std::int32_t full = -1, shorter = -1;
    internal::grid_scan_nearest(index, list, p, full2, full);
    internal::GridCellList less = list;
    --less.count;
    internal::grid_scan_nearest(index, less, p, short2, shorter);
    same += full == out[i].witness;
    caught += shorter != out[i].witness;
  }
  EXPECT_GT(compared, 1000);
  EXPECT_EQ(same, compared);
  EXPECT_GT(caught, 50);
}

}  // namespace
}  // namespace sphereguard
