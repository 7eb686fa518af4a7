#pragma once
// Random joint configurations for the tests (rad or m per joint, in the model's joint order).
#include <random>

#include <Eigen/Core>

#include "sphereguard/kinematics/robot_model.hpp"

namespace sphereguard::testing {

/// A configuration drawn uniformly within the joint limits of `model`.
inline Eigen::VectorXd random_q(std::mt19937& rng, const RobotModel& model) {
  Eigen::VectorXd q(model.num_joints());
  for (int j = 0; j < q.size(); ++j) {
    const Joint& joint = model.joints[static_cast<std::size_t>(j)];
    q[j] = std::uniform_real_distribution<double>(joint.min, joint.max)(rng);
  }
  return q;
}

}  // namespace sphereguard::testing
