#pragma once
// Joint steps between neighbouring configurations: turn equivalents (q + 2 pi k) nearest the
// previous configuration, and warnings for steps above a bound. Radians.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/kinematics/robot_model.hpp"

namespace sphereguard {

/// The default bound on one joint's step between neighbouring waypoints (rad): 90 deg.
inline constexpr double kDefaultMaxJointStep = M_PI / 2;

/// q with every joint j replaced by the turn equivalent q_j + 2 pi k (k whole) inside joint j's
/// limits that is nearest reference_j. Every joint is revolute, so the pose is the same; a joint
/// with no equivalent inside its limits (q_j itself outside them) is left as it is.
Eigen::VectorXd nearest_turns(const RobotModel& model, const Eigen::VectorXd& reference,
                              const Eigen::VectorXd& q);

/// One joint moving more than the bound between neighbouring configurations.
struct JointStepWarning {
  int from = 0;         ///< 0-based index of the first configuration; the second is from + 1
  int joint = 0;        ///< 0-based joint index
  double step = 0.0;    ///< |q[from + 1][joint] - q[from][joint]| (rad)
  std::string message;  ///< "joint 4 'j4' moves 210.3 deg between waypoints 12 and 13 (...)"
};

/// Every joint step above `bound` (rad) between neighbours s, s + 1 that are both present, in
/// order. `noun` names the items in messages ("waypoints", "configurations"), numbered from 1.
std::vector<JointStepWarning> large_joint_steps(
    const RobotModel& model, const std::vector<std::optional<Eigen::VectorXd>>& configurations,
    double bound, const std::string& noun);

}  // namespace sphereguard
