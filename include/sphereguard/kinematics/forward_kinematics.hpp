#pragma once
// Forward kinematics into a preallocated workspace (Pinocchio's Model/Data split): the model stays
// immutable, KinematicsData receives the link frames and the nozzle tip frame, all in W.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sphereguard/kinematics/robot_model.hpp"

namespace sphereguard {

/// Results of forward_kinematics for one joint vector. Sized by make_kinematics_data.
struct KinematicsData {
  /// X_WL[0] = X_WB (the base, "link 0"); X_WL[k] = frame after joint k in W (k = 1..n);
  /// X_WL[n] is the flange frame F. Joint k rotates about the z axis of X_WL[k - 1].
  std::vector<Eigen::Isometry3d> X_WL;
  /// Nozzle tip frame T in W: X_WL[n] * tool_pose_in_flange(model.tool) (origin at the tip, z along
  /// the nozzle; x, y as documented there).
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  /// Constant per model, cached by make_kinematics_data: X_FT and (cos, sin) of each joint's alpha.
  Eigen::Isometry3d X_FT = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector2d> alpha_cos_sin;
};

/// Validates the model (InputError) and allocates a workspace for it (n + 1 link frames). The
/// workspace belongs to this model: use it only with the model it was made for.
KinematicsData make_kinematics_data(const RobotModel& model);

/// The DH transform of one joint at angle q (rad): Rz(q + offset) Tz(d) Tx(a) Rx(alpha).
Eigen::Isometry3d dh_transform(const DhJoint& joint, double q);

/// Fills data.X_WL and data.X_WT for joint angles q (rad). Allocation-free. InputError if q has the
/// wrong size or a non-finite entry, or data was not made for a model with this many joints.
void forward_kinematics(const RobotModel& model, const Eigen::VectorXd& q, KinematicsData& data);

}  // namespace sphereguard
