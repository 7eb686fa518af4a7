#include "sphereguard/kinematics/forward_kinematics.hpp"

#include <cmath>
#include <string>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

KinematicsData make_kinematics_data(const RobotModel& model) {
  validate_robot_model(model);
  KinematicsData data;
  data.X_WL.assign(model.joints.size() + 1, Eigen::Isometry3d::Identity());
  data.X_WL[0] = model.X_WB;
  data.X_WT = model.X_WB;
  data.X_FT = tool_pose_in_flange(model.tool);
  for (const DhJoint& joint : model.joints) {
    data.alpha_cos_sin.emplace_back(std::cos(joint.alpha), std::sin(joint.alpha));
  }
  return data;
}

namespace {

// Rz(q + offset) Tz(d) Tx(a) Rx(alpha) with cos and sin of alpha given.
Eigen::Isometry3d dh_transform(const DhJoint& joint, double q, double ca, double sa) {
  const double theta = q + joint.offset;
  const double ct = std::cos(theta), st = std::sin(theta);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  // Rz(theta) Rx(alpha), then the origin Rz(theta) (a, 0, d).
  X.linear() << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,            //
      0.0, sa, ca;
  X.translation() << joint.a * ct, joint.a * st, joint.d;
  return X;
}

}  // namespace

Eigen::Isometry3d dh_transform(const DhJoint& joint, double q) {
  return dh_transform(joint, q, std::cos(joint.alpha), std::sin(joint.alpha));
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
  if (data.X_WL.size() != n + 1 || data.alpha_cos_sin.size() != n) {
    throw InputError("forward_kinematics: KinematicsData holds " +
                     std::to_string(data.X_WL.size()) + " frames, robot '" + model.name +
                     "' needs " + std::to_string(n + 1) + ": use make_kinematics_data(model)");
  }
  data.X_WL[0] = model.X_WB;
  for (std::size_t k = 1; k <= n; ++k) {
    const Eigen::Vector2d& cs = data.alpha_cos_sin[k - 1];
    data.X_WL[k] = data.X_WL[k - 1] * dh_transform(model.joints[k - 1], q[k - 1], cs[0], cs[1]);
  }
  data.X_WT = data.X_WL[n] * data.X_FT;
}

}  // namespace sphereguard
