// Direct tests of the motion certificate: the lever arms against sampled centre speeds, and
// certify_segment against dense sampling with brute-force clearances, on random arms and scenes.
#include "sphereguard/path/segment_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "path/segment_certifier_bound.hpp"
#include "sphereguard/query/queries.hpp"
#include "support/brute_force.hpp"
#include "support/dense_segment_check.hpp"

namespace sphereguard {
namespace {

using internal::MotionBound;
using testing::brute_min_clearance;
using testing::centres_at;
using testing::dense_min_clearance;

constexpr double kDeg = M_PI / 180.0;

// A random unit vector.
Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3 v(n(rng), n(rng), n(rng));
  while (v.norm() < 1e-3) v = Vec3(n(rng), n(rng), n(rng));
  return v.normalized();
}

// A random 6-joint arm: standard DH rows, or URDF-style joints (random origin and axis) when urdf.
RobotModel random_arm(std::mt19937& rng, bool urdf) {
  std::uniform_real_distribution<double> len(-0.35, 0.35), angle(-M_PI, M_PI);
  RobotModel model;
  model.name = urdf ? "random urdf arm" : "random dh arm";
  for (int j = 0; j < 6; ++j) {
    if (urdf) {
      Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
      origin.linear() = Eigen::AngleAxisd(angle(rng), random_unit(rng)).toRotationMatrix();
      origin.translation() = Vec3(len(rng), len(rng), len(rng));
      model.joints.push_back(axis_joint(origin, random_unit(rng), -M_PI, M_PI));
    } else {
      const double alphas[] = {0.0, M_PI / 2, -M_PI / 2, angle(rng)};
      DhJoint dh{len(rng), alphas[rng() % 4], len(rng), angle(rng), -M_PI, M_PI};
      model.joints.push_back(dh_joint(dh));
    }
  }
  return model;
}

// One to three spheres on every link (base included), centres within 0.2 m of the link origin.
RobotSpheres random_spheres(std::mt19937& rng, double min_radius, double max_radius) {
  std::uniform_real_distribution<double> c(-0.2, 0.2), r(min_radius, max_radius);
  RobotSpheres spheres;
  for (int link = 0; link <= 6; ++link) {
    const int count = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < count; ++k) {
      // Appended, not "s" + to_string(i): a GCC 12 -Wstringop-overflow false positive there.
      std::string name = "s";
      name += std::to_string(spheres.spheres.size());
      spheres.spheres.push_back({std::move(name), link, Vec3(c(rng), c(rng), c(rng)), r(rng)});
    }
  }
  return spheres;
}

Eigen::VectorXd random_q(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  Eigen::VectorXd q(6);
  for (int j = 0; j < 6; ++j) q[j] = u(rng);
  return q;
}

// For joint j alone, the centre speed |d c_i / d q_j| (central differences) never exceeds rho_ij,
// and over many random arms and configurations the largest ratio comes close to 1 (the bound is
// tight enough for a halved bound to fail: the negative control).
void expect_lever_arms_bound_speeds(bool urdf) {
  std::mt19937 rng(urdf ? 71 : 17);
  double largest_ratio = 0.0;
  int exceeded_half = 0;
  for (int arm = 0; arm < 40; ++arm) {
    const RobotModel model = random_arm(rng, urdf);
    const RobotSpheres spheres = random_spheres(rng, 0.03, 0.1);
    const Eigen::MatrixXd rho = sphere_lever_arms(model, spheres);
    ASSERT_EQ(rho.rows(), static_cast<Eigen::Index>(spheres.spheres.size()));
    ASSERT_EQ(rho.cols(), 6);
    KinematicsData data = make_kinematics_data(model);
    for (int sample = 0; sample < 50; ++sample) {
      const Eigen::VectorXd q = random_q(rng);
      for (int j = 0; j < 6; ++j) {
        const double h = 1e-6;
        Eigen::VectorXd qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        const std::vector<Vec3> cp = centres_at(model, spheres, qp, data);
        const std::vector<Vec3> cm = centres_at(model, spheres, qm, data);
        for (std::size_t i = 0; i < cp.size(); ++i) {
          const double speed = (cp[i] - cm[i]).norm() / (2 * h);
          const double bound = rho(static_cast<Eigen::Index>(i), j);
          if (spheres.spheres[i].link < j + 1) {
            EXPECT_EQ(bound, 0.0);  // joint j + 1 does not move a sphere on an earlier link
            EXPECT_LT(speed, 1e-6);
            continue;
          }
          ASSERT_LE(speed, bound + 1e-6)
              << model.name << " arm " << arm << " sphere " << i << " joint " << j + 1;
          if (bound > 0.05) {
            largest_ratio = std::max(largest_ratio, speed / bound);
            if (speed > 0.5 * bound) ++exceeded_half;
          }
        }
      }
    }
  }
  EXPECT_GT(largest_ratio, 0.9) << "the bound is far looser than the sampled speeds";
  EXPECT_GT(exceeded_half, 100) << "a halved lever arm must be exceeded (negative control)";
}

TEST(SphereLeverArms, BoundTheCentreSpeedOfRandomDhArms) {
  expect_lever_arms_bound_speeds(false);
}

TEST(SphereLeverArms, BoundTheCentreSpeedOfRandomUrdfArms) {
  expect_lever_arms_bound_speeds(true);
}

// Along a straight joint-space segment, sampled displacements never exceed sum_j rho_ij |dq_j|.
TEST(SphereLeverArms, BoundSampledDisplacementsAlongSegments) {
  std::mt19937 rng(5);
  for (int arm = 0; arm < 20; ++arm) {
    const RobotModel model = random_arm(rng, arm % 2 == 1);
    const RobotSpheres spheres = random_spheres(rng, 0.03, 0.1);
    const Eigen::MatrixXd rho = sphere_lever_arms(model, spheres);
    KinematicsData data = make_kinematics_data(model);
    for (int segment = 0; segment < 10; ++segment) {
      const Eigen::VectorXd qa = random_q(rng), qb = random_q(rng);
      const std::vector<Vec3> ca = centres_at(model, spheres, qa, data);
      const Eigen::VectorXd reach = rho * (qb - qa).cwiseAbs();
      for (int k = 1; k <= 64; ++k) {
        const double t = k / 64.0;
        const std::vector<Vec3> ct = centres_at(model, spheres, qa + t * (qb - qa), data);
        for (std::size_t i = 0; i < ct.size(); ++i) {
          ASSERT_LE((ct[i] - ca[i]).norm(), t * reach[static_cast<Eigen::Index>(i)] + 1e-9);
        }
      }
    }
  }
}

// Random arms among random obstacles (environment spheres placed near the centres of the outer
// links' spheres at other random configurations, so that many segments pass through them). Every
// certified segment is clear at joint steps of 0.05 deg; every segment that dense sampling finds
// colliding is refused.
TEST(CertifySegment, CertifiedSegmentsAreClearUnderDenseSampling) {
  std::mt19937 rng(23);
  int certified = 0, refused = 0, colliding = 0;
  for (int scene = 0; scene < 12; ++scene) {
    const RobotModel model = random_arm(rng, scene % 2 == 1);
    const RobotSpheres spheres = random_spheres(rng, 0.03, 0.06);
    KinematicsData data = make_kinematics_data(model);
    SphereSet env(0.02);
    for (int k = 0; k < 6; ++k) {
      const std::vector<Vec3> p = centres_at(model, spheres, random_q(rng), data);
      for (std::size_t i = 0; i < p.size(); ++i) {
        // On the moving links only: an obstacle at the fixed base would block every motion.
        if (spheres.spheres[i].link >= 3) env.add(p[i] + 0.08 * random_unit(rng));
      }
    }
    const SphereSet env_copy = env;  // the brute-force reference (the index reorders its own)
    const SphereIndex index(std::move(env));
    const PoseProblem problem{model, spheres, index, {}, {}, 1.0};
    PoseWorkspace ws = make_pose_workspace(problem);
    const Eigen::MatrixXd rho = sphere_lever_arms(model, spheres);
    std::uniform_real_distribution<double> step(-25 * kDeg, 25 * kDeg);
    for (int segment = 0; segment < 12; ++segment) {
      // Short segments from collision-free starts, so that both outcomes occur.
      Eigen::VectorXd qa = random_q(rng);
      for (int tries = 0;
           tries < 20 && brute_min_clearance(model, spheres, env_copy, qa, data) <= 0; ++tries) {
        qa = random_q(rng);
      }
      Eigen::VectorXd qb = qa;
      for (int j = 0; j < 6; ++j) qb[j] += step(rng);
      const SegmentCheck check = certify_segment(problem, rho, qa, qb, {}, ws);
      const int samples =
          static_cast<int>(std::ceil((qb - qa).cwiseAbs().maxCoeff() / (0.05 * kDeg)));
      double dense_min = std::numeric_limits<double>::infinity();
      for (int k = 0; k <= samples; ++k) {
        const Eigen::VectorXd q = qa + (qb - qa) * (static_cast<double>(k) / samples);
        dense_min = std::min(dense_min, brute_min_clearance(model, spheres, env_copy, q, data));
      }
      if (dense_min <= 0.0) {
        ++colliding;
        EXPECT_FALSE(check.certified)
            << "scene " << scene << " segment " << segment << ": a colliding motion was certified";
      }
      if (check.certified) {
        ++certified;
        EXPECT_GT(dense_min, 0.0);
        EXPECT_GE(check.sub_segments, 1);
        // The check's configurations are samples too: none is below the true minimum, which lies
        // within one sample step's largest centre displacement of the dense minimum.
        const double step = (rho * (qb - qa).cwiseAbs()).maxCoeff() / samples;
        EXPECT_GE(check.min_clearance, dense_min - step - 1e-6);
      } else {
        ++refused;
      }
    }
  }
  // Both outcomes must occur for the test to mean anything.
  EXPECT_GE(certified, 30);
  EXPECT_GE(colliding, 15);
  EXPECT_GE(refused, colliding);
}

// A segment whose end collides, and one through an obstacle between two clear ends, are refused;
// the same segment without the obstacle is certified.
TEST(CertifySegment, ASegmentThroughAnObstacleIsRefused) {
  std::mt19937 rng(3);
  const RobotModel model = random_arm(rng, false);
  RobotSpheres spheres;
  spheres.spheres.push_back({"tip", 6, Vec3(0, 0, 0.05), 0.04});
  KinematicsData data = make_kinematics_data(model);
  Eigen::VectorXd qa = Eigen::VectorXd::Zero(6), qb = qa;
  qa[0] = -0.6;
  qb[0] = 0.6;
  const Vec3 mid = centres_at(model, spheres, 0.5 * (qa + qb), data)[0];
  const Vec3 end = centres_at(model, spheres, qb, data)[0];
  ASSERT_GT((mid - end).norm(), 0.2) << "the random arm must move the tip sphere";
  const Eigen::MatrixXd rho = sphere_lever_arms(model, spheres);
  SphereSet far(0.02);
  far.add(mid + Vec3(0, 0, 2.0));
  const SphereIndex clear_index(far);
  const PoseProblem clear{model, spheres, clear_index, {}, {}, 1.0};
  PoseWorkspace ws = make_pose_workspace(clear);
  EXPECT_TRUE(certify_segment(clear, rho, qa, qb, {}, ws).certified);
  SphereSet obstacle(0.02);
  obstacle.add(mid);
  const SphereIndex obstacle_index(obstacle);
  const PoseProblem blocked{model, spheres, obstacle_index, {}, {}, 1.0};
  const SegmentCheck through = certify_segment(blocked, rho, qa, qb, {}, ws);
  EXPECT_FALSE(through.certified);
  EXPECT_GT(through.evaluations, 2);  // both ends were clear: it bisected down to the contact
  SphereSet at_end(0.02);
  at_end.add(end);
  const SphereIndex end_index(at_end);
  const PoseProblem end_blocked{model, spheres, end_index, {}, {}, 1.0};
  const SegmentCheck ends = certify_segment(end_blocked, rho, qa, qb, {}, ws);
  EXPECT_FALSE(ends.certified);
  EXPECT_LT(ends.min_clearance, 0.0);
}

// The axis-distance condition by construction, far from the origin: joint 1 turns a sphere 0.477 m
// from its axis (lever arm 0.9 m) through +-0.4 rad. With an obstacle 4 mm into the sphere's path
// at the midpoint, certify_segment refuses the motion; half the axis-distance bound (the negative
// control) certifies it at depth 0, and dense sampling shows it collides. With the obstacle 20 cm
// beyond the path the axis distances certify the whole segment at once, the lever arms alone only
// after bisecting.
TEST(CertifySegment, TheAxisDistanceConditionIsSoundAndAHalvedOneIsCaught) {
  const testing::SwingArm arm = testing::swing_arm(Vec3(-35.0, 60.0, 8.0));
  const RobotModel& model = arm.model;
  const RobotSpheres& spheres = arm.spheres;
  KinematicsData data = make_kinematics_data(model);
  const Eigen::Vector2d qa(-0.4, 0.3), qb(0.4, 0.3), qm(0.0, 0.3);
  const Vec3 pm = centres_at(model, spheres, qm, data)[0];
  const Vec3 axis_foot =
      model.X_WB.translation() + Vec3(0, 0, pm.z() - model.X_WB.translation().z());
  const Vec3 out = (pm - axis_foot).normalized();  // away from joint 1's axis
  const Eigen::MatrixXd rho = sphere_lever_arms(model, spheres);
  auto check = [&](double beyond, const SegmentCheckOptions& options, MotionBound bound,
                   double* dense) {
    SphereSet env(0.02);
    env.add(pm + out * (0.05 + 0.02 + beyond));
    const SphereSet env_copy = env;
    const SphereIndex index(std::move(env));
    const PoseProblem problem{model, spheres, index, {}, {}, 1.0};
    PoseWorkspace ws = make_pose_workspace(problem);
    SegmentWorkspace buffers;
    *dense = dense_min_clearance(model, spheres, env_copy, qa, qb, data);
    return internal::certify_segment_with(problem, rho, qa, qb, options, ws, buffers, bound);
  };
  double dense = 0.0;
  EXPECT_FALSE(check(-0.004, {}, MotionBound::kAxisDistance, &dense).certified);
  ASSERT_LT(dense, 0.0);
  const SegmentCheck wrong = check(-0.004, {}, MotionBound::kHalvedAxisDistance, &dense);
  EXPECT_TRUE(wrong.certified) << "the negative control: half the bound certifies a collision";
  EXPECT_EQ(wrong.depth, 0);
  SegmentCheckOptions whole;
  whole.max_depth = 0;
  EXPECT_TRUE(check(0.2, whole, MotionBound::kAxisDistance, &dense).certified);
  EXPECT_GT(dense, 0.0);
  EXPECT_FALSE(check(0.2, whole, MotionBound::kLeverArms, &dense).certified);
  const SegmentCheck lever = check(0.2, {}, MotionBound::kLeverArms, &dense);
  EXPECT_TRUE(lever.certified);
  EXPECT_GT(lever.evaluations, 2);
}

// The axis-distance condition is tight here, so that a bound 10 % weaker would certify a
// collision: joint 1 turns a sphere 5 m from its axis through +-0.2 rad, past an obstacle 2 mm into
// its path at the midpoint. Seen from the clear ends the motion is covered to 94 % (c_a / M_a +
// c_b / M_b, by the test's own distances): the condition refuses at depth 0, bisects and finds the
// contact.
TEST(CertifySegment, TheAxisDistanceConditionIsTightEnoughToCatchATenPercentWeakerBound) {
  const Vec3 base(-35.0, 60.0, 8.0);
  RobotModel model;
  model.X_WB = Eigen::Isometry3d(Eigen::Translation3d(base));
  model.joints.push_back(axis_joint(Eigen::Isometry3d::Identity(), Vec3::UnitZ(), -3, 3));
  model.joints.push_back(
      axis_joint(Eigen::Isometry3d(Eigen::Translation3d(0.3, 0, 0)), Vec3::UnitY(), -3, 3));
  RobotSpheres spheres;
  const double r = 0.05, R = 0.02, D = 5.0;
  spheres.spheres.push_back({"tip", 2, Vec3(D - 0.3, 0, 0), r});
  KinematicsData data = make_kinematics_data(model);
  const Eigen::Vector2d qa(-0.2, 0.0), qb(0.2, 0.0), qm(0.0, 0.0);
  const Vec3 pm = centres_at(model, spheres, qm, data)[0];
  ASSERT_NEAR((pm - base).norm(), D, 1e-9);
  SphereSet env(R);
  env.add(pm + (pm - base).normalized() * (r + R - 0.002));
  const SphereSet env_copy = env;
  const SphereIndex index(std::move(env));
  const PoseProblem problem{model, spheres, index, {}, {}, 1.0};
  PoseWorkspace ws = make_pose_workspace(problem);
  SegmentWorkspace buffers;
  const Eigen::MatrixXd rho = sphere_lever_arms(model, spheres);
  const double dense = dense_min_clearance(model, spheres, env_copy, qa, qb, data);
  ASSERT_LT(dense, 0.0);
  // How much of the segment the ends' clear balls cover under the axis-distance bound M = |dq_1| D.
  const double c_a = brute_min_clearance(model, spheres, env_copy, qa, data);
  const double c_b = brute_min_clearance(model, spheres, env_copy, qb, data);
  const double M = std::abs(qb[0] - qa[0]) * D;
  const double covered = c_a / M + c_b / M;
  EXPECT_GT(covered, 0.9) << "not tight: a 10 % weaker bound would still refuse at depth 0";
  EXPECT_LT(covered, 1.0);
  const SegmentCheck check = internal::certify_segment_with(problem, rho, qa, qb, {}, ws, buffers,
                                                            MotionBound::kAxisDistance);
  EXPECT_FALSE(check.certified) << "a motion 2 mm into an obstacle was certified";
  EXPECT_GT(check.evaluations, 2);  // refused after bisecting, not at an end
  EXPECT_LT(check.min_clearance, 0.0);
}

// Far from the index origin the float search may name a centre up to twice the rounding
// allowance farther than the nearest (docs/queries.md), and the clearance recomputed in double
// from it is then too high. Two environment spheres within 0.25 mm of touching the robot sphere,
// the set stored 4 km away: in some draws the sphere overlaps one while the reported clearance is
// positive (the case the check must survive), and the motion q -> q is never certified while the
// sphere overlaps.
TEST(CertifySegment, AFloatWitnessFartherThanTheNearestCertifiesNothing) {
  const testing::SwingArm arm = testing::swing_arm(Vec3(0.4, -0.2, 0.1));
  KinematicsData data = make_kinematics_data(arm.model);
  const Eigen::Vector2d q(0.2, 0.3);
  const Vec3 p = centres_at(arm.model, arm.spheres, q, data)[0];
  const double r = arm.spheres.spheres[0].radius, R = 0.02;
  const Eigen::MatrixXd rho = sphere_lever_arms(arm.model, arm.spheres);
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> off(-2.5e-4, 2.5e-4);  // about 2 float steps at 4 km
  std::normal_distribution<double> g(0.0, 1.0);
  int overlapping = 0, looked_free = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    SphereSet env(R, Vec3(-4000.0, 0.0, 0.0));
    const Vec3 u = Vec3(g(rng), g(rng), g(rng)).normalized();
    const Vec3 v = Vec3(g(rng), g(rng), g(rng)).normalized();
    if (u.dot(v) > 0.5) continue;  // two distinct spheres
    env.add(p + (r + R + off(rng)) * u);
    env.add(p + (r + R + off(rng)) * v);
    const SphereSet copy = env;
    const SphereIndex index(std::move(env));
    const double truth = testing::brute_clearance(copy, {p, r});
    if (truth >= 0.0) continue;
    ++overlapping;
    const QuerySphere body{p, r};
    looked_free += distance(index, std::span(&body, 1), {}).min_clearance > 0.0;
    const PoseProblem problem{arm.model, arm.spheres, index, {}, {}, 1.0};
    PoseWorkspace ws = make_pose_workspace(problem);
    EXPECT_FALSE(certify_segment(problem, rho, q, q, {}, ws).certified)
        << "trial " << trial << ": the sphere overlaps by " << -truth << " m";
  }
  EXPECT_GT(overlapping, 300);
  EXPECT_GT(looked_free, 10) << "the float search seldom named the farther centre";
}

}  // namespace
}  // namespace sphereguard
