#pragma once
// Forward kinematics into a preallocated workspace (Pinocchio's Model/Data split): the model stays
// immutable, KinematicsData receives the link frames, the joint frames and the nozzle tip frame,
// all in W.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sphereguard/kinematics/robot_model.hpp"

namespace sphereguard {

/// Results of forward_kinematics for one joint vector. Sized by make_kinematics_data.
struct KinematicsData {
  /// X_WL[0] = X_WB (the base, "link 0"); X_WL[k] = frame after joint k in W (k = 1..n);
  /// X_WL[n] is the flange frame F.
  std::vector<Eigen::Isometry3d> X_WL;
  /// X_WJ[k - 1] = the joint frame of joint k in W (X_WL[k - 1] X_PJ): joint k rotates about its z
  /// axis, through its origin. For a DH joint (X_PJ = I) it equals X_WL[k - 1].
  std::vector<Eigen::Isometry3d> X_WJ;
  /// Nozzle tip frame T in W: X_WL[n] * tool_pose_in_flange(model.tool) (origin at the tip, z along
  /// the nozzle; x, y as documented there).
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  /// Constant per model, cached by make_kinematics_data: X_FT, and per joint whether X_PJ is the
  /// identity (then the product with it is skipped).
  Eigen::Isometry3d X_FT = Eigen::Isometry3d::Identity();
  std::vector<char> X_PJ_is_identity;
};

/// Validates the model (InputError) and allocates a workspace for it (n + 1 link frames, n joint
/// frames). The workspace belongs to this model: use it only with the model it was made for.
KinematicsData make_kinematics_data(const RobotModel& model);

/// The DH transform of one joint at angle q (rad): Rz(q + offset) Tz(d) Tx(a) Rx(alpha).
Eigen::Isometry3d dh_transform(const DhJoint& joint, double q);

/// Fills data.X_WL, data.X_WJ and data.X_WT for joint angles q (rad). Allocation-free. InputError
/// if q has the wrong size or a non-finite entry, or data was not made for a model with this many
/// joints.
void forward_kinematics(const RobotModel& model, const Eigen::VectorXd& q, KinematicsData& data);

}  // namespace sphereguard
