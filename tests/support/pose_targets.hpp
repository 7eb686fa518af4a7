#pragma once
// Pose-solver test targets: the nozzle target that a configuration reaches exactly.
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/pose/pose_problem.hpp"

namespace sphereguard::testing {

/// The target q reaches exactly: the default stand-off ahead of the tip along the nozzle axis,
/// approached along it (W). Leaves ws.kinematics at q.
inline PoseTarget target_reached_at(const RobotModel& model, const Eigen::VectorXd& q,
                                    PoseWorkspace& ws) {
  forward_kinematics(model, q, ws.kinematics);
  PoseTarget target;
  const Vec3 axis = ws.kinematics.X_WT.linear().col(2);
  target.target = ws.kinematics.X_WT.translation() + target.task.standoff * axis;
  target.normal = -axis;
  return target;
}

}  // namespace sphereguard::testing
