// collide_configurations and distance_configurations (forward kinematics in float blocks) against
// brute force: the double forward_kinematics, sphere_centres and a loop over every environment
// sphere, on random DH and URDF-style robots (6 and 7 joints, link-0 spheres included), the paper
// and covering spheres of the Denso, random configurations and random environments, near the
// world origin and 1 km away; one, two and three threads; the entry checks.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/robot/configuration_queries.hpp"
#include "support/brute_force.hpp"
#include "support/random_robot.hpp"

namespace sphereguard {
namespace {

// A robot with its spheres and an environment around its base.
struct Case {
  RobotModel model;
  RobotSpheres spheres;
  SphereIndex index;
};

Case random_case(std::mt19937& rng, int trial, const Vec3& base_W) {
  Case c;
  if (trial % 4 == 3) {
    c.model = denso_vm6083(base_W);
    c.spheres =
        trial % 8 == 3 ? paper_spheres(c.model) : covering_spheres(c.model, denso_link_capsules());
  } else {
    c.model = testing::random_robot(rng, trial % 2 == 0 ? 6 : 7, trial % 4 == 0, base_W);
    c.spheres = testing::random_spheres(rng, c.model, 3 + trial % 20);
  }
  const SphereSet local = trial % 3 == 0 ? testing::random_cube_set(rng, 3000, 0.03, 8.0)
                                         : testing::random_cube_set(rng, 150, 0.05, 4.0);
  c.index = SphereIndex(testing::translated(local, base_W, base_W + Vec3(0.4, 0.0, -0.2)));
  return c;
}

// Double kinematics: the robot's bodies at configuration q (row `c` of q).
std::vector<QuerySphere> double_bodies(const Case& k, const std::vector<double>& q, std::size_t c) {
  const int n = k.model.num_joints();
  KinematicsData data = make_kinematics_data(k.model);
  forward_kinematics(k.model, Eigen::Map<const Eigen::VectorXd>(q.data() + c * n, n), data);
  std::vector<Vec3> centres;
  sphere_centres(k.spheres, data, centres);
  std::vector<QuerySphere> bodies;
  for (std::size_t i = 0; i < centres.size(); ++i)
    bodies.push_back({centres[i], k.spheres.spheres[i].radius});
  return bodies;
}

double brute_min_clearance(const Case& k, const std::vector<QuerySphere>& bodies) {
  double best = INFINITY;
  for (const QuerySphere& b : bodies)
    best = std::min(best, testing::brute_clearance(k.index.spheres(), b));
  return best;
}

TEST(BatchSphereCentres, MatchDoubleKinematics) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 24; ++trial) {
    const Case k = random_case(rng, trial, trial % 3 == 0 ? Vec3(1000, -500, 20) : Vec3::Zero());
    const BatchRobot robot(k.model, k.spheres);
    const std::vector<double> q = testing::random_rows(rng, k.model.num_joints(), 37, 6.0);
    const std::vector<Vec3> centres = batch_sphere_centres(robot, q, BatchOptions{1});
    const std::size_t per = k.spheres.spheres.size();
    ASSERT_EQ(centres.size(), 37 * per);
    for (std::size_t c = 0; c < 37; ++c) {
      const std::vector<QuerySphere> bodies = double_bodies(k, q, c);
      for (std::size_t i = 0; i < per; ++i)
        ASSERT_LE((centres[c * per + i] - bodies[i].center).norm(), 1e-5) << trial << " " << c;
    }
    EXPECT_EQ(centres, batch_sphere_centres(robot, q, BatchOptions{2}));
  }
}

// Never free when the double kinematics overlaps (clearance < padding); never in collision when
// the double clearance exceeds padding + tolerance + the index's allowance + the float kinematics'
// bound; both kinds of configuration occur.
TEST(CollideConfigurations, ConservativeAgainstBruteForce) {
  std::mt19937 rng(6);
  std::size_t colliding = 0, free = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const Vec3 base = trial % 3 == 1 ? Vec3(-1000, 700, 30) : Vec3::Zero();
    const Case k = random_case(rng, trial, base);
    const BatchRobot robot(k.model, k.spheres);
    const CollideRequest request{trial % 2 == 0 ? 0.0 : 0.02, 1e-6};
    const std::size_t configs = 203;
    const std::vector<double> q = testing::random_rows(rng, k.model.num_joints(), configs, 3.2);
    const std::vector<std::uint8_t> hits =
        collide_configurations(k.index, robot, q, request, BatchOptions{1});
    ASSERT_EQ(hits.size(), configs);
    const double slack = request.contact_tolerance + k.index.rounding_allowance(1.0) +
                         batch_error_bound(robot, k.index.spheres().origin()) + 1e-9;
    for (std::size_t c = 0; c < configs; ++c) {
      const double clearance = brute_min_clearance(k, double_bodies(k, q, c));
      if (clearance < request.padding) {
        ASSERT_EQ(hits[c], 1) << "trial " << trial << " config " << c << " clearance " << clearance;
        ++colliding;
      } else if (clearance > request.padding + slack) {
        ASSERT_EQ(hits[c], 0) << "trial " << trial << " config " << c << " clearance " << clearance;
        ++free;
      }
    }
    EXPECT_EQ(hits, collide_configurations(k.index, robot, q, request, BatchOptions{2}));
    // Three threads: an arena of their own where the calling one has fewer or more.
    EXPECT_EQ(hits, collide_configurations(k.index, robot, q, request, BatchOptions{3}));
  }
  EXPECT_GT(colliding, 500u);
  EXPECT_GT(free, 500u);
}

// The float kinematics' error bound stays below 1e-4 m for arms near their environment, and the
// padding a configuration needs to collide is found to within it (a configuration just outside
// the padding is free, just inside collides).
TEST(CollideConfigurations, DecidesAtThePaddingWithinTheBound) {
  std::mt19937 rng(7);
  const Case k = random_case(rng, 3, Vec3::Zero());
  const BatchRobot robot(k.model, k.spheres);
  const double bound = batch_error_bound(robot, k.index.spheres().origin());
  EXPECT_LT(bound, 1e-4);
  const std::vector<double> q = testing::random_rows(rng, 6, 64, 3.0);
  int checked = 0;
  for (std::size_t c = 0; c < 64; ++c) {
    const double clearance = brute_min_clearance(k, double_bodies(k, q, c));
    if (clearance < 0.01) continue;
    const std::vector<double> one(q.begin() + 6 * c, q.begin() + 6 * (c + 1));
    const double margin = 1e-6 + k.index.rounding_allowance(1.0) + bound + 1e-6;
    EXPECT_EQ(collide_configurations(k.index, robot, one, {clearance - margin, 1e-6})[0], 0);
    EXPECT_EQ(collide_configurations(k.index, robot, one, {clearance + 1e-7, 1e-6})[0], 1);
    ++checked;
  }
  EXPECT_GT(checked, 5);
}

TEST(DistanceConfigurations, MatchesBruteForce) {
  std::mt19937 rng(8);
  int near = 0;
  for (int trial = 0; trial < 16; ++trial) {
    const Vec3 base = trial % 4 == 1 ? Vec3(800, 0, -300) : Vec3::Zero();
    const Case k = random_case(rng, trial, base);
    const BatchRobot robot(k.model, k.spheres);
    const DistanceRequest request{trial % 2 == 0 ? 1.0 : 0.1};
    const std::size_t configs = 61;
    const std::vector<double> q = testing::random_rows(rng, k.model.num_joints(), configs, 3.2);
    const std::vector<ConfigurationDistance> d =
        distance_configurations(k.index, robot, q, request, BatchOptions{1});
    ASSERT_EQ(d.size(), configs);
    for (std::size_t c = 0; c < configs; ++c) {
      const std::vector<QuerySphere> bodies = double_bodies(k, q, c);
      const double expected = brute_min_clearance(k, bodies);
      if (expected < request.cutoff - 1e-4) {
        ASSERT_FALSE(d[c].beyond_cutoff) << trial << " " << c;
        ASSERT_NEAR(d[c].min_clearance, expected, 1e-5) << trial << " " << c;
        // The reported body and witness give the reported clearance.
        const QuerySphere& b = bodies[static_cast<std::size_t>(d[c].min_body)];
        const double witness_clearance =
            (b.center - k.index.spheres().center(static_cast<std::size_t>(d[c].witness))).norm() -
            b.radius - k.index.radius();
        ASSERT_NEAR(witness_clearance, d[c].min_clearance, 1e-5);
        ++near;
      } else if (expected > request.cutoff + 1e-4) {
        ASSERT_TRUE(d[c].beyond_cutoff) << trial << " " << c;
        ASSERT_EQ(d[c].min_clearance, request.cutoff);
        ASSERT_EQ(d[c].witness, -1);
      }
    }
    const std::vector<ConfigurationDistance> two =
        distance_configurations(k.index, robot, q, request, BatchOptions{2});
    for (std::size_t c = 0; c < configs; ++c) {
      EXPECT_EQ(two[c].min_clearance, d[c].min_clearance);
      EXPECT_EQ(two[c].witness, d[c].witness);
    }
  }
  EXPECT_GT(near, 300);
}

// Negative control: the same configurations on a robot whose spheres are 5 cm larger give other
// answers (the comparison above can fail).
TEST(DistanceConfigurations, OtherRadiiDisagree) {
  std::mt19937 rng(9);
  const Case k = random_case(rng, 3, Vec3::Zero());
  RobotSpheres bigger = k.spheres;
  for (RobotSphere& s : bigger.spheres) s.radius += 0.05;
  const std::vector<double> q = testing::random_rows(rng, 6, 16, 3.0);
  const auto a = distance_configurations(k.index, BatchRobot(k.model, k.spheres), q);
  const auto b = distance_configurations(k.index, BatchRobot(k.model, bigger), q);
  int differ = 0;
  for (std::size_t c = 0; c < 16; ++c)
    differ += std::abs(a[c].min_clearance - b[c].min_clearance) > 0.04;
  EXPECT_GT(differ, 8);
}

TEST(ConfigurationQueries, CheckTheirInputOnceAtEntry) {
  const RobotModel model = denso_vm6083();
  const BatchRobot robot(model, paper_spheres(model));
  SphereSet set(0.05);
  set.add(Vec3(1, 0, 0));
  const SphereIndex index(std::move(set));
  EXPECT_THROW(collide_configurations(index, robot, std::vector<double>(7, 0.0)), InputError);
  std::vector<double> q(12, 0.1);
  q[8] = NAN;
  EXPECT_THROW(collide_configurations(index, robot, q), InputError);
  q[8] = 2e6;
  EXPECT_THROW(distance_configurations(index, robot, q), InputError);
  q[8] = 0.1;
  EXPECT_THROW(collide_configurations(index, robot, q, {NAN, 1e-6}), InputError);
  EXPECT_THROW(collide_configurations(index, robot, q, {0.0, -1.0}), InputError);
  EXPECT_THROW(distance_configurations(index, robot, q, {0.0}), InputError);
  EXPECT_EQ(collide_configurations(index, robot, q).size(), 2u);
  EXPECT_TRUE(collide_configurations(index, robot, {}).empty());
  RobotSpheres bad = paper_spheres(model);
  bad.spheres[0].radius = -1;
  EXPECT_THROW(BatchRobot(model, bad), InputError);
  bad.spheres[0].radius = 0.1;
  bad.spheres[0].link = 9;
  EXPECT_THROW(BatchRobot(model, bad), InputError);
}

}  // namespace
}  // namespace sphereguard
