#pragma once
// The independent references of the segment-check tests: exact double forward kinematics of the
// robot spheres and their brute-force clearance to an environment, at one configuration.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/robot/robot_spheres.hpp"
#include "support/brute_force.hpp"

namespace sphereguard::testing {

/// The robot spheres' centres at q (m, W), from the double forward kinematics.
inline std::vector<Vec3> centres_at(const RobotModel& model, const RobotSpheres& spheres,
                                    const Eigen::VectorXd& q, KinematicsData& data) {
  forward_kinematics(model, q, data);
  std::vector<Vec3> p;
  sphere_centres(spheres, data, p);
  return p;
}

/// The smallest brute-force clearance of any robot sphere at q (m).
inline double brute_min_clearance(const RobotModel& model, const RobotSpheres& spheres,
                                  const SphereSet& env, const Eigen::VectorXd& q,
                                  KinematicsData& data) {
  const std::vector<Vec3> p = centres_at(model, spheres, q, data);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    best = std::min(best, brute_clearance(env, {p[i], spheres.spheres[i].radius}));
  }
  return best;
}

/// The segment tests' constructed arm, its base at `base` (W, m): joint 1 turns about z at the
/// base, joint 2 about y 0.3 m out along x, and one sphere "tip" (radius 0.05 m) sits 0.6 m along
/// joint 2's z. At q2 = 0.3 rad the tip is 0.477 m from joint 1's axis (lever arm 0.9 m).
struct SwingArm {
  RobotModel model;
  RobotSpheres spheres;
};
inline SwingArm swing_arm(const Vec3& base) {
  SwingArm arm;
  arm.model.X_WB = Eigen::Isometry3d(Eigen::Translation3d(base));
  arm.model.joints.push_back(axis_joint(Eigen::Isometry3d::Identity(), Vec3::UnitZ(), -3, 3));
  arm.model.joints.push_back(
      axis_joint(Eigen::Isometry3d(Eigen::Translation3d(0.3, 0, 0)), Vec3::UnitY(), -3, 3));
  arm.spheres.spheres.push_back({"tip", 2, Vec3(0, 0, 0.6), 0.05});
  return arm;
}

/// The smallest brute-force clearance (m) over configurations of q_a -> q_b at most 0.05 deg apart
/// in the largest joint move.
inline double dense_min_clearance(const RobotModel& model, const RobotSpheres& spheres,
                                  const SphereSet& env, const Eigen::VectorXd& qa,
                                  const Eigen::VectorXd& qb, KinematicsData& data) {
  const double step = 0.05 * M_PI / 180.0;
  const int samples =
      std::max(1, static_cast<int>(std::ceil((qb - qa).cwiseAbs().maxCoeff() / step)));
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) / samples;
    best = std::min(best, brute_min_clearance(model, spheres, env, (1 - t) * qa + t * qb, data));
  }
  return best;
}

}  // namespace sphereguard::testing
