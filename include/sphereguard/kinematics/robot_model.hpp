#pragma once
// The immutable robot model (Pinocchio's Model): a chain of revolute joints, each a fixed
// transform, a rotation about the z axis of its joint frame and another fixed transform (standard
// DH and URDF joints are both of this form), the base pose in the world and the nozzle (tool).
// Metres and radians; results of algorithms go to a separate KinematicsData
// (forward_kinematics.hpp).
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sphereguard/core/types.hpp"

namespace sphereguard {

/// One revolute joint in standard DH form (Craig's "standard", not modified): the frame after joint
/// i is the frame before it times Rz(theta) Tz(d) Tx(a) Rx(alpha), with theta = q_i + offset.
struct DhJoint {
  double a = 0.0;       ///< link length along the new x axis (m)
  double alpha = 0.0;   ///< link twist about the new x axis (rad)
  double d = 0.0;       ///< link offset along the previous z axis (m)
  double offset = 0.0;  ///< joint angle offset: theta = q + offset (rad)
  double min = 0.0;     ///< lower joint limit on q (rad)
  double max = 0.0;     ///< upper joint limit on q (rad)
};

/// One revolute joint of the chain: the link frame after it is the link frame before it (P) times
/// X_PJ Rz(q + offset) X_JL. X_PJ places the joint frame J in P (the joint turns about J's z axis,
/// through J's origin); X_JL places the next link frame L in J after the rotation. Metres, radians.
struct Joint {
  std::string name;                                        ///< for messages ("" = "joint k")
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< joint frame in the previous link
  Eigen::Isometry3d X_JL = Eigen::Isometry3d::Identity();  ///< next link in the rotated joint
  double offset = 0.0;                                     ///< rotation angle = q + offset (rad)
  double min = 0.0;                                        ///< lower joint limit on q (rad)
  double max = 0.0;                                        ///< upper joint limit on q (rad)
};

/// The nozzle, fixed to the flange frame F (the frame after the last joint).
struct Tool {
  Vec3 position_F = Vec3::Zero();  ///< nozzle tip in F (m)
  Vec3 axis_F = Vec3::UnitZ();     ///< unit nozzle direction (blast direction) in F
};

/// A serial arm: base frame B in the world W, joints 1..n, tool on the flange. Never changes.
struct RobotModel {
  std::string name;
  std::vector<Joint> joints;                               ///< joint i + 1 at index i
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< base frame B in W
  Tool tool;

  int num_joints() const { return static_cast<int>(joints.size()); }
};

/// True when every q[j] (rad) lies within joint j's [min, max]; q has num_joints() entries.
bool joints_in_limits(const RobotModel& model, const Eigen::VectorXd& q);

/// The first joint (0-based) whose q[j] (rad) lies outside its [min, max], or -1 when none does.
int first_joint_outside_limits(const RobotModel& model, const Eigen::VectorXd& q);

/// "joint 2 'j2' at 140.0 deg, outside its limits [-90.0, 135.0] deg": joint j (0-based) of q.
std::string joint_limits_message(const RobotModel& model, const Eigen::VectorXd& q, int j);

/// The joint of a standard DH row: X_PJ = I, X_JL = Tz(d) Tx(a) Rx(alpha), same offset and limits.
Joint dh_joint(const DhJoint& dh, std::string name = {});

/// A URDF-style revolute joint: `origin` is the joint's origin in the parent link frame P, `axis`
/// (unit, in the origin frame) its rotation axis; the child link frame is origin * R(axis, q +
/// offset). Stored as X_PJ = origin * A, X_JL = A^T with A a rotation taking z to `axis` (A = I
/// when axis is +z). InputError for a non-finite value or an axis whose norm is not 1 (to 1e-6).
Joint axis_joint(const Eigen::Isometry3d& origin, const Vec3& axis, double min, double max,
                 std::string name = {}, double offset = 0.0);

/// The transform from the link frame before the joint to the one after it at q (rad):
/// X_PJ Rz(q + offset) X_JL.
Eigen::Isometry3d joint_transform(const Joint& joint, double q);

/// "joint k 'name'" (k 1-based) for messages about joint index i.
std::string joint_label(const RobotModel& model, std::size_t i);

/// The origin of joint 1's frame in W (m): fixed for every q, joint 1 turns about an axis through
/// it. The arm's "base" for reach messages.
Vec3 arm_origin_W(const RobotModel& model);

/// An upper bound (m) on the distance of the nozzle tip from arm_origin_W over every q: the sum of
/// the lengths of the fixed transforms after joint 1's rotation (X_JL of every joint, X_PJ of the
/// later ones) and of the tool offset. A target farther than this plus the stand-off is out of
/// reach.
double tip_reach_bound(const RobotModel& model);

/// Joint limits beyond this are refused (rad): 4 turns each way (1440 deg), past every arm's range,
/// so that no configuration within the limits leaves the kinematics' and the motion bound's range.
inline constexpr double kMaxJointLimit = 8.0 * 3.14159265358979323846;

/// Throws InputError (naming the field) for an empty chain, a non-finite joint value, limit or tool
/// value, a limit beyond +-kMaxJointLimit, min > max, a tool axis whose norm is not 1 (to 1e-9), or
/// an X_WB, X_PJ or X_JL that is not a rigid transform (rotation orthonormal with det +1 to 1e-9).
void validate_robot_model(const RobotModel& model);

/// The pose X_FT of the nozzle tip frame T in the flange frame F. Origin: tool.position_F. z axis:
/// tool.axis_F. x axis: the flange x axis projected onto the plane normal to z and normalised; when
/// the nozzle is within ~26 deg of the flange x axis (|x_F . z| > 0.9) the flange y axis is
/// projected instead, and y = z cross x. Constant for a given tool, so X_WT = X_WF X_FT is smooth
/// in q.
Eigen::Isometry3d tool_pose_in_flange(const Tool& tool);

/// The standard DH table of the Denso VM-6083D-W used by denso_vm6083 (joint 1 first).
///
/// (a m, alpha rad, d m, offset rad): J1 (0.180, -pi/2, 0.475, 0), J2 (0.385, 0, 0, -pi/2),
/// J3 (-0.100, pi/2, 0, pi/2), J4 (0, -pi/2, 0.445, 0), J5 (0, pi/2, 0, 0), J6 (0, 0, 0.090, 0).
/// These DH values are a public teaching model of this robot (the UTS robotics toolbox), not a
/// Denso datasheet. Joint limits (deg, the paper's Table 1): [-170, 170] [-90, 135] [-10, 165]
/// [-185, 185] [-120, 120] [-360, 360].
std::vector<DhJoint> denso_vm6083_dh();

/// The Denso VM-6083D-W (joints from denso_vm6083_dh, named j1..j6) with its base at
/// base_position_W (base axes parallel to W). Tool: the nozzle tip 0.15 m along the flange z axis,
/// pointing along it. At q = 0 the arm stands straight up: flange at (0.08, 0, 1.395) in B.
RobotModel denso_vm6083(const Vec3& base_position_W = Vec3(0, 0, -0.30));

}  // namespace sphereguard
