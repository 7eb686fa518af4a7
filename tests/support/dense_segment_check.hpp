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
