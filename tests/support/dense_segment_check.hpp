#pragma once
// The independent references of the segment-check tests: exact double forward kinematics of the
// robot spheres and their brute-force clearance to an environment, at one configuration.
#include <algorithm>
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

}  // namespace sphereguard::testing
