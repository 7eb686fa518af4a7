#include "sphereguard/kinematics/forward_kinematics.hpp"

#include <cmath>
#include <string>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

KinematicsData make_kinematics_data(const RobotModel& model) {
  validate_robot_model(model);
  KinematicsData data;
  data.X_WL.assign(model.joints.size() + 1, Eigen::Isometry3d::Identity());
  data.X_WJ.assign(model.joints.size(), Eigen::Isometry3d::Identity());
  data.X_WL[0] = model.X_WB;
  data.X_WT = model.X_WB;
  data.X_FT = tool_pose_in_flange(model.tool);
  for (const Joint& joint : model.joints) {
    data.X_PJ_is_identity.push_back(joint.X_PJ.matrix() == Eigen::Matrix4d::Identity() ? 1 : 0);
  }
  return data;
}

namespace {

// out = Rz(theta) X with cos and sin of theta given: rows 0 and 1 of X's 4x4 matrix turn (its
// rotation and origin), rows 2 and 3 stay.
void rotate_z(double ct, double st, const Eigen::Isometry3d& X, Eigen::Isometry3d& out) {
  const Eigen::Matrix4d& M = X.matrix();
  Eigen::Matrix4d& O = out.matrix();
  for (int c = 0; c < 4; ++c) {
    const double a = M(0, c), b = M(1, c);
    O(0, c) = ct * a - st * b;
    O(1, c) = st * a + ct * b;
    O(2, c) = M(2, c);
    O(3, c) = M(3, c);
  }
}

}  // namespace

Eigen::Isometry3d dh_transform(const DhJoint& joint, double q) {
  const double theta = q + joint.offset;
  Eigen::Isometry3d X;
  rotate_z(std::cos(theta), std::sin(theta), dh_joint(joint).X_JL, X);
  return X;
}

void forward_kinematics(const RobotModel& model, const Eigen::VectorXd& q, KinematicsData& data) {
  const std::size_t n = model.joints.size();
  if (static_cast<std::size_t>(q.size()) != n) {
    throw InputError("forward_kinematics: expected " + std::to_string(n) +
                     " joint angles for robot '" + model.name + "', got " +
                     std::to_string(q.size()));
  }
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q[i])) {
      require_finite(q[i], "forward_kinematics: q[" + std::to_string(i) + "]");
    }
  }
  if (data.X_WL.size() != n + 1 || data.X_WJ.size() != n || data.X_PJ_is_identity.size() != n) {
    throw InputError("forward_kinematics: KinematicsData holds " +
                     std::to_string(data.X_WL.size()) + " frames, robot '" + model.name +
                     "' needs " + std::to_string(n + 1) + ": use make_kinematics_data(model)");
  }
  data.X_WL[0] = model.X_WB;
  for (std::size_t k = 1; k <= n; ++k) {
    const Joint& joint = model.joints[k - 1];
    Eigen::Isometry3d& X_WJ = data.X_WJ[k - 1];
    if (data.X_PJ_is_identity[k - 1]) {
      X_WJ = data.X_WL[k - 1];
    } else {
      X_WJ = data.X_WL[k - 1] * joint.X_PJ;
    }
    const double theta = q[static_cast<Eigen::Index>(k - 1)] + joint.offset;
    Eigen::Isometry3d X_JL_turned;
    rotate_z(std::cos(theta), std::sin(theta), joint.X_JL, X_JL_turned);
    data.X_WL[k] = X_WJ * X_JL_turned;
  }
  data.X_WT = data.X_WL[n] * data.X_FT;
}

}  // namespace sphereguard
