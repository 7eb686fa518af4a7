// The fast certified segment check (SegmentCertifier) against an independent dense sampler: exact
// double forward kinematics every 0.05 deg along the segment and brute-force sphere overlap, on
// random arms (DH and URDF-style, 3 to 7 joints, sphere groups), random obstacles, robot radii and
// clearances, bases far from the origin; with negative controls (a halved motion bound is caught),
// an independent check that the axis-distance motion bound holds and is attained, and its
// agreement with the lever-arm bound and the distance-based certify_segment.
#include "sphereguard/path/segment_certifier.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "path/segment_certifier_bound.hpp"
#include "sphereguard/core/error.hpp"
#include "support/dense_segment_check.hpp"
#include "support/random_robot.hpp"

namespace sphereguard {
namespace {

using internal::MotionBound;
using testing::brute_min_clearance;
using testing::centres_at;
using testing::dense_min_clearance;

constexpr double kOneDegree = M_PI / 180.0;

Eigen::VectorXd random_configuration(std::mt19937& rng, int joints) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  Eigen::VectorXd q(joints);
  for (int j = 0; j < joints; ++j) q[j] = u(rng);
  return q;
}

// Spheres sorted by link, so that runs on one link form the batch model's groups.
RobotSpheres grouped_spheres(std::mt19937& rng, const RobotModel& model, int count) {
  RobotSpheres spheres = testing::random_spheres(rng, model, count);
  std::stable_sort(spheres.spheres.begin(), spheres.spheres.end(),
                   [](const RobotSphere& a, const RobotSphere& b) { return a.link < b.link; });
  for (RobotSphere& s : spheres.spheres) s.radius = std::min(s.radius, 0.08);
  return spheres;
}

// Obstacles near the moving spheres' centres at other random configurations, so that many
// segments pass close to or through them.
SphereSet random_obstacles(std::mt19937& rng, const RobotModel& model, const RobotSpheres& spheres,
                           KinematicsData& data) {
  std::normal_distribution<double> n(0.0, 0.06);
  SphereSet env(0.02);
  for (int k = 0; k < 5; ++k) {
    const std::vector<Vec3> p =
        centres_at(model, spheres, random_configuration(rng, model.num_joints()), data);
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (spheres.spheres[i].link >= 2) env.add(p[i] + Vec3(n(rng), n(rng), n(rng)));
    }
  }
  return env;
}

// A certified segment never has a dense sample within the clearance of an obstacle; a segment
// that dense sampling finds within it is refused. Both outcomes must occur. Every segment the
// lever-arm bound certifies the axis-distance bound certifies too, with no more evaluations; the
// agreement with certify_segment (the distance bisection, margin raised by twice the clearance) is
// reported. Negative control: the same certifier with half the motion bound certifies some
// segments that dense sampling finds within the clearance.
TEST(SegmentCertifier, CertifiedSegmentsAreClearUnderDenseSampling) {
  std::mt19937 rng(1414);
  int certified = 0, refused = 0, colliding = 0, both = 0, only_new = 0, only_old = 0;
  int lever_certified = 0, halved_wrong = 0;
  long evaluations = 0, lever_evaluations = 0;  // over the segments both bounds certify
  std::uniform_real_distribution<double> clearances(0.0, 0.03);
  for (int scene = 0; scene < 24; ++scene) {
    const int joints = 3 + scene % 5;
    // Every third scene far from the index's origin (floats lose digits there).
    const Vec3 base = scene % 3 == 2 ? Vec3(41.5, -63.25, 12.0) : Vec3(0.1, -0.2, 0);
    const RobotModel model = testing::random_robot(rng, joints, scene % 2 == 0, base);
    const RobotSpheres spheres = grouped_spheres(rng, model, 4 + scene % 7);
    KinematicsData data = make_kinematics_data(model);
    SphereSet env = random_obstacles(rng, model, spheres, data);
    const SphereSet env_copy = env;  // the reference (the index reorders its own)
    const SphereIndex index(std::move(env));
    const PoseProblem problem{model, spheres, index, {}, {}, 1.0};
    const double clearance = scene % 4 == 0 ? 0.0 : clearances(rng);
    SegmentCertifier certifier(problem, {}, clearance);
    SegmentCertifier lever(problem, {}, clearance), halved(problem, {}, clearance);
    internal::set_motion_bound(lever, MotionBound::kLeverArms);
    internal::set_motion_bound(halved, MotionBound::kHalvedAxisDistance);
    SegmentCheckOptions old_options;
    old_options.margin += 2 * clearance;
    PoseWorkspace ws = make_pose_workspace(problem);
    const Eigen::MatrixXd rho = sphere_lever_arms(model, spheres);
    std::uniform_real_distribution<double> step(-25 * kOneDegree, 25 * kOneDegree);
    for (int segment = 0; segment < 10; ++segment) {
      Eigen::VectorXd qa = random_configuration(rng, joints);
      for (int tries = 0;
           tries < 30 && brute_min_clearance(model, spheres, env_copy, qa, data) <= clearance;
           ++tries) {
        qa = random_configuration(rng, joints);
      }
      Eigen::VectorXd qb = qa;
      for (int j = 0; j < joints; ++j) qb[j] += step(rng);
      const SegmentCheck check = certifier.certify(qa, qb);
      const double dense = dense_min_clearance(model, spheres, env_copy, qa, qb, data);
      const bool old_certified = certify_segment(problem, rho, qa, qb, old_options, ws).certified;
      const SegmentCheck lever_check = lever.certify(qa, qb);
      if (lever_check.certified) {
        ++lever_certified;
        EXPECT_TRUE(check.certified) << "scene " << scene << " segment " << segment;
        EXPECT_LE(check.evaluations, lever_check.evaluations);
        evaluations += check.evaluations;
        lever_evaluations += lever_check.evaluations;
      }
      const bool halved_certified = halved.certify(qa, qb).certified;
      if (dense <= clearance) {
        ++colliding;
        EXPECT_FALSE(check.certified) << "scene " << scene << " segment " << segment
                                      << ": a motion within the clearance was certified";
        EXPECT_FALSE(old_certified);
        EXPECT_FALSE(lever_check.certified);
        halved_wrong += halved_certified;
      }
      both += check.certified && old_certified;
      only_new += check.certified && !old_certified;
      only_old += !check.certified && old_certified;
      if (check.certified) {
        ++certified;
        EXPECT_GT(dense, clearance);
        EXPECT_GE(check.sub_segments, 1);
        EXPECT_GE(check.evaluations, check.sub_segments);
        EXPECT_TRUE(check.failure.empty());
        EXPECT_TRUE(std::isnan(check.min_clearance));  // not measured
      } else {
        ++refused;
        EXPECT_FALSE(check.failure.empty());
      }
    }
  }
  std::printf(
      "certified %d (lever-arm bound %d, evaluations %ld vs %ld on those), refused %d (%d within "
      "the clearance, %d of them certified by the halved bound); with certify_segment: both %d, "
      "only the new check %d, only certify_segment %d\n",
      certified, lever_certified, evaluations, lever_evaluations, refused, colliding, halved_wrong,
      both, only_new, only_old);
  EXPECT_GE(certified, 60);
  EXPECT_GE(colliding, 15);
  EXPECT_GE(halved_wrong, 1) << "the negative control found nothing: the test has no teeth";
  EXPECT_LT(evaluations, lever_evaluations);
  // certify_segment's lever-arm bound certifies little the axis bound does not.
  EXPECT_LE(only_old, (certified + refused) / 20);
}

// Joint axes (origin o_j and unit direction a_j, W) and the centre of sphere `i` at q (rad): the
// chain composed here in double from the model's transforms, independently of the kinematics.
struct ReferenceAxes {
  std::vector<Vec3> origin, axis;
  Vec3 centre;
};

ReferenceAxes reference_axes(const RobotModel& model, const RobotSphere& sphere,
                             const Eigen::VectorXd& q) {
  ReferenceAxes out;
  Eigen::Isometry3d X = model.X_WB;
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joints[static_cast<std::size_t>(j)];
    const Eigen::Isometry3d J = X * joint.X_PJ;
    out.origin.push_back(J.translation());
    out.axis.push_back(J.linear().col(2));
    const Eigen::Isometry3d L =
        J * Eigen::AngleAxisd(q[j] + joint.offset, Vec3::UnitZ()) * joint.X_JL;
    if (j + 1 == sphere.link) out.centre = L * sphere.center_L;
    X = L;
  }
  if (sphere.link == 0) out.centre = model.X_WB * sphere.center_L;
  return out;
}

// The bound itself, checked with the reference chain on random arms (DH and URDF-style, 2-7
// joints): for every q with |q_j - q_m,j| <= h_j the centre moves at most sum_j h_j D_j(q_m) from
// its place at q_m, D_j its distance from joint j's axis at q_m. It is attained: some motion comes
// within 1 % of it, so any smaller bound is wrong on some motion. (No second-order term in the
// later joints' moves is needed although D_j changes inside the box: docs/design.md section 6.)
TEST(SegmentCertifier, AxisDistanceBoundHoldsAndIsAttained) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0.0;
  int cases = 0;
  for (int arm = 0; arm < 60; ++arm) {
    const int joints = 2 + arm % 6;
    const RobotModel model = testing::random_robot(rng, joints, arm % 2 == 0, Vec3(3, -2, 1));
    const RobotSpheres spheres = testing::random_spheres(rng, model, 3);
    KinematicsData data = make_kinematics_data(model);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd qm = random_configuration(rng, joints);
      Eigen::VectorXd h(joints);
      for (int j = 0; j < joints; ++j) h[j] = unit(rng) < 0.3 ? 0.0 : 0.8 * unit(rng);
      for (const RobotSphere& sphere : spheres.spheres) {
        const ReferenceAxes m = reference_axes(model, sphere, qm);
        double bound = 0.0;
        for (int j = 0; j < std::min(sphere.link, joints); ++j) {
          bound += h[j] * m.axis[static_cast<std::size_t>(j)]
                              .cross(m.centre - m.origin[static_cast<std::size_t>(j)])
                              .norm();
        }
        if (bound < 1e-6) continue;
        for (int sample = 0; sample < 16; ++sample) {
          Eigen::VectorXd q = qm;
          for (int j = 0; j < joints; ++j)
            q[j] += h[j] * (sample % 2 == 0 ? (unit(rng) < 0.5 ? -1 : 1) : 2 * unit(rng) - 1);
          const Vec3 p = reference_axes(model, sphere, q).centre;
          const double moved = (p - m.centre).norm();
          EXPECT_LE(moved, bound * (1 + 1e-12) + 1e-12);
          worst = std::max(worst, moved / bound);
          ++cases;
        }
      }
    }
    // The reference chain agrees with the library's forward kinematics.
    const Eigen::VectorXd q = random_configuration(rng, joints);
    const std::vector<Vec3> p = centres_at(model, spheres, q, data);
    for (std::size_t i = 0; i < p.size(); ++i)
      EXPECT_LT((reference_axes(model, spheres.spheres[i], q).centre - p[i]).norm(), 1e-12);
  }
  std::printf("%d motions, largest move / bound %.6f\n", cases, worst);
  EXPECT_GT(cases, 5000);
  EXPECT_GT(worst, 0.99);
}

// Negative control by construction, far from the origin: one joint turns a sphere 0.48 m from its
// axis through +-0.4 rad, and an obstacle touches the sphere's path at the segment's end, just
// inside the full bound at the midpoint. The axis-distance and lever-arm bounds refuse the segment;
// half the bound certifies it, and dense sampling shows it collides.
TEST(SegmentCertifier, AHalvedMotionBoundIsCaught) {
  const testing::SwingArm arm = testing::swing_arm(Vec3(40.0, -25.0, 12.0));
  const RobotModel& model = arm.model;
  const RobotSpheres& spheres = arm.spheres;
  KinematicsData data = make_kinematics_data(model);
  const Eigen::Vector2d qa(-0.4, 0.3), qb(0.4, 0.3), qm(0.0, 0.3);
  const Vec3 pm = centres_at(model, spheres, qm, data)[0];
  const Vec3 pb = centres_at(model, spheres, qb, data)[0];
  const Vec3 u = (pb - pm).normalized();
  SphereSet env(0.02);
  env.add(pb + u * (0.05 + 0.02 - 0.004));  // 4 mm into the sphere at q_b
  const SphereSet env_copy = env;
  const SphereIndex index(std::move(env));
  const PoseProblem problem{model, spheres, index, {}, {}, 1.0};
  ASSERT_LT(dense_min_clearance(model, spheres, env_copy, qa, qb, data), 0.0);
  SegmentCertifier certifier(problem), lever(problem), halved(problem);
  internal::set_motion_bound(lever, MotionBound::kLeverArms);
  internal::set_motion_bound(halved, MotionBound::kHalvedAxisDistance);
  EXPECT_FALSE(certifier.certify(qa, qb).certified);
  EXPECT_FALSE(lever.certify(qa, qb).certified);
  const SegmentCheck wrong = halved.certify(qa, qb);
  EXPECT_TRUE(wrong.certified) << wrong.failure;
  EXPECT_EQ(wrong.depth, 0);
  // The same motion with the obstacle 1 cm beyond the path: the axis bound certifies it.
  SphereSet clear_env(0.02);
  clear_env.add(pb + u * (0.05 + 0.02 + 0.01));
  const SphereIndex clear_index(std::move(clear_env));
  const PoseProblem clear{model, spheres, clear_index, {}, {}, 1.0};
  SegmentCertifier clear_check(clear);
  EXPECT_TRUE(clear_check.certify(qa, qb).certified);
}

// The same certificate in both directions: the pieces' midpoints are the same numbers.
TEST(SegmentCertifier, IsSymmetric) {
  std::mt19937 rng(77);
  int compared = 0;
  for (int scene = 0; scene < 6; ++scene) {
    const RobotModel model = testing::random_robot(rng, 6, scene % 2 == 0, Vec3::Zero());
    const RobotSpheres spheres = grouped_spheres(rng, model, 8);
    KinematicsData data = make_kinematics_data(model);
    const SphereIndex index(random_obstacles(rng, model, spheres, data));
    const PoseProblem problem{model, spheres, index, {}, {}, 1.0};
    SegmentCertifier certifier(problem);
    for (int segment = 0; segment < 10; ++segment) {
      const Eigen::VectorXd qa = random_configuration(rng, 6);
      const Eigen::VectorXd qb = qa + 0.3 * random_configuration(rng, 6);
      const SegmentCheck ab = certifier.certify(qa, qb), ba = certifier.certify(qb, qa);
      ASSERT_EQ(ab.certified, ba.certified);
      if (!ab.certified) continue;
      EXPECT_EQ(ab.evaluations, ba.evaluations);
      EXPECT_EQ(ab.sub_segments, ba.sub_segments);
      EXPECT_EQ(ab.depth, ba.depth);
      ++compared;
    }
  }
  EXPECT_GE(compared, 10);
}

// Negative controls on one arm: a segment through an obstacle between two clear ends is refused
// (after more than one test), a segment ending in an obstacle is refused, the same motion without
// the obstacle is certified, and a demanded clearance larger than the gap is refused.
TEST(SegmentCertifier, ASegmentThroughAnObstacleIsRefused) {
  std::mt19937 rng(3);
  const RobotModel model = testing::random_robot(rng, 6, true, Vec3::Zero());
  RobotSpheres spheres;
  spheres.spheres.push_back({"tip", 6, Vec3(0, 0, 0.05), 0.04});
  KinematicsData data = make_kinematics_data(model);
  Eigen::VectorXd qa = Eigen::VectorXd::Zero(6), qb = qa;
  qa[0] = -0.6;
  qb[0] = 0.6;
  const Vec3 mid = centres_at(model, spheres, 0.3 * qa + 0.7 * qb, data)[0];
  const Vec3 end = centres_at(model, spheres, qb, data)[0];
  ASSERT_GT((mid - end).norm(), 0.1) << "the random arm must move the tip sphere";
  SphereSet far(0.02);
  far.add(mid + Vec3(0, 0, 2.0));
  const SphereIndex far_index(far);
  const PoseProblem clear{model, spheres, far_index, {}, {}, 1.0};
  SegmentCertifier clear_check(clear);
  const SegmentCheck free = clear_check.certify(qa, qb);
  EXPECT_TRUE(free.certified) << free.failure;
  // The obstacle's gap is about 2 - 0.06 m from the nearest point: 3 m of clearance is refused.
  SegmentCertifier wide(clear, {}, 3.0);
  EXPECT_FALSE(wide.certify(qa, qb).certified);

  SphereSet obstacle(0.02);
  obstacle.add(mid);
  const SphereIndex obstacle_index(obstacle);
  const PoseProblem blocked{model, spheres, obstacle_index, {}, {}, 1.0};
  SegmentCertifier through(blocked);
  ASSERT_TRUE(through.state_valid(qa));
  ASSERT_TRUE(through.state_valid(qb));
  ASSERT_FALSE(through.state_valid(0.3 * qa + 0.7 * qb));
  const SegmentCheck crossing = through.certify(qa, qb);
  EXPECT_FALSE(crossing.certified);
  EXPECT_GT(crossing.evaluations, 1);
  EXPECT_NE(crossing.failure.find("within the clearance"), std::string::npos) << crossing.failure;
  // Without explanations: the same verdict and work, no message; a certified segment is unchanged.
  through.set_explain_failures(false);
  const SegmentCheck quiet = through.certify(qa, qb);
  EXPECT_FALSE(quiet.certified);
  EXPECT_EQ(quiet.evaluations, crossing.evaluations);
  EXPECT_TRUE(quiet.failure.empty()) << quiet.failure;
  clear_check.set_explain_failures(false);
  const SegmentCheck free_quiet = clear_check.certify(qa, qb);
  EXPECT_TRUE(free_quiet.certified);
  EXPECT_EQ(free_quiet.evaluations, free.evaluations);
  through.set_explain_failures(true);
  EXPECT_EQ(through.certify(qa, qb).failure, crossing.failure);

  SphereSet at_end(0.02);
  at_end.add(end);
  const SphereIndex end_index(at_end);
  const PoseProblem end_blocked{model, spheres, end_index, {}, {}, 1.0};
  SegmentCertifier ends(end_blocked);
  EXPECT_FALSE(ends.certify(qa, qb).certified);
  EXPECT_FALSE(ends.certify(qb, qa).certified);
}

// State checks never call a configuration valid that brute force finds within the clearance, and
// call most clear ones valid.
TEST(SegmentCertifier, StateChecksAgreeWithBruteForce) {
  std::mt19937 rng(91);
  int valid = 0, invalid = 0;
  for (int scene = 0; scene < 6; ++scene) {
    const RobotModel model = testing::random_robot(rng, 5, scene % 2 == 0, Vec3::Zero());
    const RobotSpheres spheres = grouped_spheres(rng, model, 9);
    KinematicsData data = make_kinematics_data(model);
    SphereSet env = random_obstacles(rng, model, spheres, data);
    const SphereSet env_copy = env;
    const SphereIndex index(std::move(env));
    const PoseProblem problem{model, spheres, index, {}, {}, 1.0};
    const double clearance = 0.02 * (scene % 2);
    SegmentCertifier certifier(problem, {}, clearance);
    std::vector<double> rows;
    std::vector<double> brute;
    for (int k = 0; k < 40; ++k) {
      const Eigen::VectorXd q = random_configuration(rng, 5);
      rows.insert(rows.end(), q.data(), q.data() + 5);
      brute.push_back(brute_min_clearance(model, spheres, env_copy, q, data));
      const bool ok = certifier.state_valid(q);
      if (brute.back() < clearance) {
        EXPECT_FALSE(ok) << "scene " << scene << " q " << k;
      }
      if (brute.back() > clearance + 1e-4) {
        EXPECT_TRUE(ok) << "scene " << scene << " q " << k;
      }
      ++(ok ? valid : invalid);
    }
    // first_invalid: the first configuration state_valid refuses.
    int expected = -1;
    for (int k = 0; k < 40 && expected < 0; ++k) {
      if (!certifier.state_valid(Eigen::Map<const Eigen::VectorXd>(rows.data() + 5 * k, 5)))
        expected = k;
    }
    EXPECT_EQ(certifier.first_invalid(rows.data(), 40), expected);
  }
  EXPECT_GT(valid, 20);
  EXPECT_GT(invalid, 20);
}

// A robot sphere below the certificate's radius is refused without evaluations; bad inputs are
// InputErrors; new options take effect without a new certifier.
TEST(SegmentCertifier, RefusalsAndInputErrors) {
  std::mt19937 rng(5);
  const RobotModel model = testing::random_robot(rng, 4, true, Vec3::Zero());
  const RobotSpheres spheres = grouped_spheres(rng, model, 5);
  SphereSet env(0.02);
  env.add(Vec3(5, 5, 5));
  const SphereIndex index(env);
  PoseProblem problem{model, spheres, index, {}, {}, 1.0};
  const Eigen::VectorXd qa = Eigen::VectorXd::Zero(4), qb = Eigen::VectorXd::Constant(4, 0.5);
  SegmentCertifier certifier(problem);
  EXPECT_TRUE(certifier.certify(qa, qb).certified);
  problem.certified_robot_radius = 1.0;
  SegmentCertifier uncertified(problem);
  const SegmentCheck refused = uncertified.certify(qa, qb);
  EXPECT_FALSE(refused.certified);
  EXPECT_EQ(refused.evaluations, 0);
  EXPECT_FALSE(refused.failure.empty());
  // At the boundary: the smallest sphere exactly at the certified radius is covered, one the
  // smallest step below it is not (both checks, the collide-based and the distance-based).
  double smallest = INFINITY;
  for (const RobotSphere& s : spheres.spheres) smallest = std::min(smallest, s.radius);
  PoseWorkspace ws = make_pose_workspace(problem);
  const Eigen::MatrixXd rho = sphere_lever_arms(model, spheres);
  for (const double certified : {smallest, std::nextafter(smallest, INFINITY)}) {
    problem.certified_robot_radius = certified;
    const bool covered = certified == smallest;
    EXPECT_EQ(SegmentCertifier(problem).certify(qa, qb).certified, covered) << certified;
    EXPECT_EQ(certify_segment(problem, rho, qa, qb, {}, ws).certified, covered) << certified;
  }
  problem.certified_robot_radius = 1.0;
  EXPECT_THROW(certifier.certify(qa, Eigen::VectorXd::Zero(3)), InputError);
  Eigen::VectorXd bad = qb;
  bad[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(certifier.certify(qa, bad), InputError);
  EXPECT_THROW(SegmentCertifier(problem, {}, -1.0), InputError);
  EXPECT_THROW(SegmentCertifier(problem, {31, 1e-6}), InputError);
  EXPECT_THROW(certifier.set_options({12, -1.0}, 0.0), InputError);
  // Depth 0 allows the whole segment as one piece only: this long motion needs more.
  certifier.set_options({0, 1e-6}, 0.0);
  SphereSet near(0.02);
  near.add(Vec3(0.6, 0, 0));
  const SphereIndex near_index(near);
  const PoseProblem near_problem{model, spheres, near_index, {}, {}, 1.0};
  SegmentCertifier shallow(near_problem, {0, 1e-6});
  SegmentCertifier deep(near_problem);
  const Eigen::VectorXd qc = Eigen::VectorXd::Constant(4, 2.5);
  const SegmentCheck s = shallow.certify(qa, qc), d = deep.certify(qa, qc);
  EXPECT_LE(s.depth, 0);
  if (d.certified && d.depth > 0) {
    EXPECT_FALSE(s.certified);
  }
}

}  // namespace
}  // namespace sphereguard
