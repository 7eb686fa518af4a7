// The kernels of every instruction set this CPU runs (scalar, AVX2 + FMA, AVX-512) against each
// other and against brute force on randomized scenes: collide (never free when a sphere overlaps),
// distance, the nearest centres of point lists, the tree search, the collide step of configuration
// blocks and the block kinematics (1e-5 m of the double kinematics); the SPHEREGUARD_ISA choice;
// and negative controls (a wrongly padded collide and a perturbed angle are caught).
#include <cmath>
#include <cstdlib>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "kinematics/block_kinematics.hpp"
#include "simd/kernels.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/query/query_types.hpp"
#include "sphereguard/simd/kernel_isa.hpp"
#include "sphereguard/spheres/sphere_index.hpp"
#include "support/brute_force.hpp"
#include "support/kernel_tables.hpp"
#include "support/random_robot.hpp"

namespace sphereguard {
namespace {

using internal::Isa;
using internal::Kernels;

using testing::available_kernels;

std::string name(const Kernels* k) {
  return std::string(internal::isa_name(k->isa));
}

// A random scene: cube or plane sets, with and without the grid, near the world origin or 1 km away
// (stored about a nearby origin).
SphereIndex random_index(std::mt19937& rng, int trial) {
  const Vec3 far = trial % 4 == 3 ? Vec3(1000.0, -700.0, 300.0) : Vec3::Zero();
  const double radius = std::uniform_real_distribution<double>(0.005, 0.05)(rng);
  const std::size_t n = trial % 3 == 0 ? 3000 : 37 + static_cast<std::size_t>(trial) * 11;
  const SphereSet local = trial % 2 == 0 ? testing::random_cube_set(rng, n, radius, 3.0)
                                         : testing::random_plane_set(rng, n, radius);
  GridOptions grid;
  grid.enabled = trial % 5 != 4;
  return SphereIndex(testing::translated(local, far, far + Vec3(0.2, -0.1, 0.3)), grid);
}

// Bodies near the surfaces (contact distance +- 2 cm of a random sphere) and anywhere around.
std::vector<QuerySphere> random_bodies(std::mt19937& rng, const SphereIndex& index, std::size_t n) {
  const SphereSet& s = index.spheres();
  std::uniform_int_distribution<std::size_t> pick(0, s.size() - 1);
  std::uniform_real_distribution<double> delta(-0.02, 0.02), radius(0.0, 0.15), u(-2.5, 2.5);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<QuerySphere> bodies(n);
  for (std::size_t i = 0; i < n; ++i) {
    QuerySphere& b = bodies[i];
    b.radius = i % 4 == 0 ? 0.0 : radius(rng);
    const Vec3 c = s.center(pick(rng));
    if (i % 3 != 2) {
      const Vec3 dir = Vec3(g(rng), g(rng), g(rng)).normalized();
      b.center = c + (b.radius + s.radius() + delta(rng)) * dir;
    } else {
      b.center = c + Vec3(u(rng), u(rng), u(rng));
    }
  }
  return bodies;
}

// Checks a collide answer against the brute-force clearance: contact below the padding must be
// reported, and nothing beyond padding + tolerance + the float allowance. The number of violations.
int collide_violations(const Kernels& k, const SphereIndex& index,
                       const std::vector<QuerySphere>& bodies, const CollideRequest& request,
                       double padding_error = 0.0) {
  int bad = 0;
  CollideRequest used = request;
  used.padding += padding_error;
  for (const QuerySphere& b : bodies) {
    const double clearance = testing::brute_clearance(index.spheres(), b);
    const double limit = b.radius + index.radius() + request.padding + request.contact_tolerance;
    const double slack = index.rounding_allowance(limit) + 1e-9;
    const bool hit = k.collide_bodies(index, std::span<const QuerySphere>(&b, 1), used);
    if (clearance < request.padding && !hit) ++bad;  // free while a sphere overlaps
    if (clearance > request.padding + request.contact_tolerance + slack && hit) ++bad;
  }
  return bad;
}

TEST(IsaKernels, ScalarIsAlwaysThereAndTheChoiceIsTheFastestOrTheForcedOne) {
  const auto all = available_kernels();
  ASSERT_FALSE(all.empty());
  EXPECT_EQ(all.front()->isa, Isa::scalar);
  const char* forced = std::getenv("SPHEREGUARD_ISA");
  const std::string expected = forced != nullptr && *forced != '\0' ? forced : name(all.back());
  EXPECT_EQ(std::string(kernel_isa()), expected);
  EXPECT_EQ(name(&internal::kernels()), expected);
  EXPECT_EQ(available_isas().size(), all.size());
  std::printf("kernels: %s (available:", expected.c_str());
  for (const Kernels* k : all) std::printf(" %s", name(k).c_str());
  std::printf(")\n");
}

TEST(IsaKernels, UnknownOrUnavailableSettingsAreRefused) {
  const char* before = std::getenv("SPHEREGUARD_ISA");
  const std::optional<std::string> saved =
      before != nullptr ? std::optional<std::string>(before) : std::nullopt;
  ::setenv("SPHEREGUARD_ISA", "sse9", 1);
  try {
    internal::chosen_isa();
    ADD_FAILURE() << "SPHEREGUARD_ISA=sse9 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected scalar, avx2 or avx512"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(kernel_isa(), InputError);
  for (Isa isa : internal::kAllIsas) {
    ::setenv("SPHEREGUARD_ISA", std::string(internal::isa_name(isa)).c_str(), 1);
    if (internal::kernels_for(isa) != nullptr) {
      EXPECT_EQ(internal::chosen_isa(), isa);
    } else {
      EXPECT_THROW(internal::chosen_isa(), InputError) << internal::isa_name(isa);
    }
  }
  ::unsetenv("SPHEREGUARD_ISA");
  EXPECT_EQ(internal::chosen_isa(), available_kernels().back()->isa);
  if (saved) ::setenv("SPHEREGUARD_ISA", saved->c_str(), 1);
}

TEST(IsaKernels, CollideNeverSaysFreeWhenASphereOverlapsOnAnyIsa) {
  std::mt19937 rng(15);
  const auto all = available_kernels();
  int hits = 0, misses = 0, differ = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const SphereIndex index = random_index(rng, trial);
    const std::vector<QuerySphere> bodies = random_bodies(rng, index, 300);
    const CollideRequest request{trial % 3 == 0 ? 0.0 : 0.01 * (trial % 4), 1e-6};
    for (const Kernels* k : all) {
      EXPECT_EQ(collide_violations(*k, index, bodies, request), 0) << name(k) << " trial " << trial;
    }
    // Every instruction set gives the same answer for each body and for lists of 5 bodies.
    for (std::size_t i = 0; i + 5 <= bodies.size(); i += 5) {
      const std::span<const QuerySphere> one(&bodies[i], 1), five(&bodies[i], 5);
      const bool a = all.front()->collide_bodies(index, one, request);
      (a ? hits : misses) += 1;
      const bool list = all.front()->collide_bodies(index, five, request);
      for (const Kernels* k : all) {
        differ += k->collide_bodies(index, one, request) != a;
        differ += k->collide_bodies(index, five, request) != list;
      }
    }
  }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(hits, 100);  // both answers are exercised
  EXPECT_GT(misses, 100);
}

TEST(IsaKernels, NegativeControlAWronglyPaddedCollideIsCaught) {
  std::mt19937 rng(16);
  const SphereIndex index = random_index(rng, 1);
  const std::vector<QuerySphere> bodies = random_bodies(rng, index, 400);
  for (const Kernels* k : available_kernels()) {
    EXPECT_GT(collide_violations(*k, index, bodies, {0.0, 1e-6}, -0.01), 0) << name(k);
    EXPECT_GT(collide_violations(*k, index, bodies, {0.0, 1e-6}, +0.01), 0) << name(k);
  }
}

TEST(IsaKernels, DistanceNearestPointsAndTreeSearchMatchBruteForceOnAnyIsa) {
  std::mt19937 rng(17);
  const auto all = available_kernels();
  for (int trial = 0; trial < 16; ++trial) {
    const SphereIndex index = random_index(rng, trial);
    const SphereSet& s = index.spheres();
    const std::vector<QuerySphere> bodies = random_bodies(rng, index, 120);
    const DistanceRequest request{trial % 2 == 0 ? 0.5 : 10.0};
    // Float squares pick the witness: a tie within float rounding may pick another centre.
    const double tolerance = 1e-6 + index.rounding_allowance(3.0);
    std::vector<float> points, start2;
    for (const QuerySphere& b : bodies) {
      const Vec3 d = b.center - s.origin();
      for (int a = 0; a < 3; ++a) points.push_back(static_cast<float>(d[a]));
      const double limit = b.radius + s.radius() + request.cutoff;
      start2.push_back(static_cast<float>(limit * limit));
    }
    for (const Kernels* k : all) {
      std::vector<SphereClearance> out(bodies.size());
      k->distance_bodies(index, bodies, request, out);
      std::vector<float> best2 = start2;
      std::vector<std::int32_t> witness(bodies.size(), -1);
      k->nearest_points(index, points.data(), 3, 1, bodies.size(), best2.data(), witness.data());
      for (std::size_t i = 0; i < bodies.size(); ++i) {
        const double brute = testing::brute_clearance(s, bodies[i]);
        const std::string where =
            name(k) + " trial " + std::to_string(trial) + " body " + std::to_string(i);
        if (brute < request.cutoff - tolerance) {
          ASSERT_FALSE(out[i].beyond_cutoff) << where;
          EXPECT_NEAR(out[i].clearance, brute, tolerance) << where;
          ASSERT_GE(witness[i], 0) << where;
          const double found =
              (bodies[i].center - s.center(static_cast<std::size_t>(witness[i]))).norm() -
              bodies[i].radius - s.radius();
          EXPECT_NEAR(found, brute, tolerance) << where;
          // The tree alone, seeded by the grid's answer's neighbour or not at all.
          float tree2 = start2[i];
          std::int32_t tree_witness = -1;
          k->tree_nearest(index, &points[3 * i], tree2, tree_witness, i % 2 == 0 ? -1 : witness[i]);
          ASSERT_GE(tree_witness, 0) << where;
          EXPECT_NEAR((bodies[i].center - s.center(static_cast<std::size_t>(tree_witness))).norm() -
                          bodies[i].radius - s.radius(),
                      brute, tolerance)
              << where;
        } else if (brute > request.cutoff + tolerance) {
          EXPECT_TRUE(out[i].beyond_cutoff) << where;
          EXPECT_LT(witness[i], 0) << where;
        }
      }
    }
  }
}

TEST(IsaKernels, ConfigurationBlockCollideStepMatchesBruteForceOnAnyIsa) {
  // A block of 8 lanes of 6 points each (frame I), ungrouped but for one group of points 3..5
  // bounded by slot 6; reach = the points' radii + R.
  std::mt19937 rng(18);
  const auto all = available_kernels();
  constexpr std::size_t kSlots = 7, kLanes = internal::kBlockWidth;
  int hits = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const SphereIndex index = random_index(rng, trial);
    const SphereSet& s = index.spheres();
    std::vector<float> points(kSlots * 3 * kLanes), reach(kSlots), reach2(kSlots);
    std::vector<std::uint8_t> active(kSlots, 1);
    std::vector<double> radius(kSlots);
    const std::vector<QuerySphere> bodies = random_bodies(rng, index, 6 * kLanes);
    for (std::size_t lane = 0; lane < kLanes; ++lane) {
      Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
      for (std::size_t slot = 0; slot < 6; ++slot) {
        const QuerySphere& b = bodies[lane * 6 + slot];
        // Members 3..5 within 5 cm of member 3 (so within 0.1 m of their box's middle).
        const Vec3 anchor = bodies[lane * 6 + 3].center;
        const Vec3 c = slot <= 3 ? b.center : anchor + 0.05 * (b.center - anchor).normalized();
        const Vec3 d = c - s.origin();
        for (int a = 0; a < 3; ++a)
          points[(slot * 3 + static_cast<std::size_t>(a)) * kLanes + lane] =
              static_cast<float>(d[a]);
        if (slot >= 3) {
          lo = lo.cwiseMin(d);
          hi = hi.cwiseMax(d);
        }
      }
      const Vec3 mid = 0.5 * (lo + hi);
      for (int a = 0; a < 3; ++a)
        points[(6 * 3 + static_cast<std::size_t>(a)) * kLanes + lane] = static_cast<float>(mid[a]);
    }
    for (std::size_t slot = 0; slot < 6; ++slot)
      radius[slot] = 0.02 + 0.01 * static_cast<double>(slot);
    radius[6] = 0.1 + 0.07 + 1e-3;  // holds members 3..5: |member - mid| <= 0.1, radii <= 0.07
    for (std::size_t slot = 0; slot < kSlots; ++slot) {
      double limit = radius[slot] + s.radius();
      limit += index.rounding_allowance(limit) + 1e-6;
      reach[slot] = static_cast<float>(limit);
      reach2[slot] = static_cast<float>(limit * limit);
    }
    const std::vector<std::uint32_t> slot = {0, 1, 2, 6}, first = {0, 1, 2, 3, 6},
                                     member = {0, 1, 2, 3, 4, 5};
    internal::LaneGroups groups;
    groups.slot = slot.data();
    groups.first = first.data();
    groups.member = member.data();
    groups.count = slot.size();
    groups.reach = reach.data();
    groups.reach2 = reach2.data();
    groups.active = active.data();
    for (const Kernels* k : all) {
      std::uint8_t out[kLanes];
      k->collide_lanes(index, groups, points.data(), kLanes, out);
      for (std::size_t lane = 0; lane < kLanes; ++lane) {
        double clearance = INFINITY;
        for (std::size_t m = 0; m < 6; ++m) {
          Vec3 c;
          for (int a = 0; a < 3; ++a)
            c[a] = points[(m * 3 + static_cast<std::size_t>(a)) * kLanes + lane];
          clearance = std::min(clearance, testing::brute_clearance(s, {s.origin() + c, radius[m]}));
        }
        const std::string where = name(k) + " trial " + std::to_string(trial);
        if (clearance < 0.0) {
          EXPECT_EQ(out[lane], 1) << where;  // overlapping: never free
        } else if (clearance > 1e-5) {
          EXPECT_EQ(out[lane], 0) << where;
        }
        hits += k == all.front() && out[lane];
      }
    }
  }
  EXPECT_GT(hits, 20);
}

// The block kinematics of `k`: points of `count` configurations (rows of q) in W.
std::vector<Vec3> block_points(const Kernels& k, const internal::BlockChain& chain,
                               const internal::PlacedChain& placed, const double* q,
                               std::size_t count) {
  const auto n = static_cast<std::size_t>(chain.joints);
  std::vector<float> r(n * internal::kBlockLanes), a(r.size()), b(r.size());
  std::vector<float> out(chain.slots * 3 * internal::kBlockLanes);
  internal::block_angles(chain, q, count, r.data(), a.data(), b.data());
  k.block_points(chain, placed, r.data(), a.data(), b.data(), out.data());
  std::vector<Vec3> points;
  for (std::size_t lane = 0; lane < count; ++lane) {
    for (std::size_t i = 0; i < chain.slots; ++i) {
      Vec3 p;
      for (std::size_t x = 0; x < 3; ++x) p[x] = out[(i * 3 + x) * internal::kBlockLanes + lane];
      points.push_back(placed.origin_W + p);
    }
  }
  return points;
}

// The float chain of a robot's spheres, placed at its first joint's origin.
struct SphereChain {
  std::vector<int> links;
  std::vector<Vec3> points_L;
  internal::BlockChain chain;
  internal::PlacedChain placed;
  SphereChain(const RobotModel& model, const RobotSpheres& spheres) {
    for (const RobotSphere& s : spheres.spheres) {
      links.push_back(s.link);
      points_L.push_back(s.center_L);
    }
    chain = internal::make_block_chain(model, links, points_L);
    placed = internal::place_chain(chain, chain.X_WJ0.translation());
  }
};

// Worst distance (m) between each ISA's block kinematics and the double kinematics on random DH
// and URDF chains of 1-8 joints; `perturb` (rad) is added to joint 1 of the double reference.
double worst_block_error(const Kernels& k, double perturb) {
  std::mt19937 rng(19);
  double worst = 0.0;
  for (int trial = 0; trial < 60; ++trial) {
    const int joints = 1 + trial % 8;
    const RobotModel model =
        testing::random_robot(rng, joints, trial % 2 == 0, Vec3(0.5 * trial, -0.3, 0.2));
    const RobotSpheres spheres = testing::random_spheres(rng, model, 1 + trial % 17);
    const SphereChain sc(model, spheres);
    const std::vector<int>& links = sc.links;
    const std::vector<Vec3>& points_L = sc.points_L;
    const internal::BlockChain& chain = sc.chain;
    const internal::PlacedChain& placed = sc.placed;
    const std::size_t count = 1 + static_cast<std::size_t>(trial) % internal::kBlockLanes;
    const std::vector<double> q = testing::random_rows(rng, joints, count, 7.0);
    const std::vector<Vec3> got = block_points(k, chain, placed, q.data(), count);
    KinematicsData data = make_kinematics_data(model);
    for (std::size_t c = 0; c < count; ++c) {
      Eigen::VectorXd qc = Eigen::Map<const Eigen::VectorXd>(q.data() + c * joints, joints);
      qc[0] += perturb;
      forward_kinematics(model, qc, data);
      for (std::size_t i = 0; i < links.size(); ++i) {
        const Vec3 expected = data.X_WL[static_cast<std::size_t>(links[i])] * points_L[i];
        worst = std::max(worst, (got[c * chain.slots + i] - expected).norm());
      }
    }
  }
  return worst;
}

TEST(IsaKernels, BlockKinematicsMatchTheDoubleKinematicsOnAnyIsa) {
  const auto all = available_kernels();
  for (const Kernels* k : all) {
    const double worst = worst_block_error(*k, 0.0);
    EXPECT_LE(worst, 1e-5) << name(k);
    std::printf("block kinematics %s: worst error %.3g m\n", name(k).c_str(), worst);
  }
  // The instruction sets agree with each other to float rounding.
  std::mt19937 rng(20);
  const RobotModel model = testing::random_robot(rng, 7, false, Vec3(1.0, 2.0, 0.5));
  const RobotSpheres spheres = testing::random_spheres(rng, model, 33);
  const SphereChain sc(model, spheres);
  const internal::BlockChain& chain = sc.chain;
  const internal::PlacedChain& placed = sc.placed;
  const std::vector<double> q = testing::random_rows(rng, 7, internal::kBlockLanes, 3.0);
  const std::vector<Vec3> first = block_points(*all.front(), chain, placed, q.data(), 8);
  for (const Kernels* k : all) {
    const std::vector<Vec3> other = block_points(*k, chain, placed, q.data(), 8);
    for (std::size_t i = 0; i < first.size(); ++i)
      EXPECT_LE((other[i] - first[i]).norm(), 2e-6) << name(k);
  }
}

TEST(IsaKernels, NegativeControlAPerturbedAngleIsCaught) {
  for (const Kernels* k : available_kernels())
    EXPECT_GT(worst_block_error(*k, 1e-3), 1e-5) << name(k);
}

}  // namespace
}  // namespace sphereguard
