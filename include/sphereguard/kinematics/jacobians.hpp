#pragma once
// Analytic (geometric) Jacobians of a revolute chain, read from a KinematicsData that
// forward_kinematics has filled. World frame W; column j - 1 belongs to joint j, which rotates
// about the z axis z_{j-1} of its joint frame X_WJ[j - 1] through its origin o_{j-1} (for a DH
// joint that is the frame X_WL[j - 1]). All functions are allocation-free.
#include <Eigen/Core>

#include "sphereguard/core/types.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/kinematics/robot_model.hpp"

namespace sphereguard {

using Jacobian3 = Eigen::Matrix<double, 3, Eigen::Dynamic>;  ///< 3 x n (one column per joint)
using Jacobian6 = Eigen::Matrix<double, 6, Eigen::Dynamic>;  ///< 6 x n (linear; angular)

/// J = d p_W / d q (m/rad) for a point at p_W (in W) rigidly attached to frame `link` (0 = base,
/// k = frame after joint k): column j - 1 = z_{j-1} x (p_W - o_{j-1}) for j <= link, zero after.
/// InputError unless 0 <= link <= n and J has n columns.
void point_jacobian(const RobotModel& model, const KinematicsData& data, int link, const Vec3& p_W,
                    Eigen::Ref<Jacobian3> J);

/// J = d v_W / d q (1/rad) for a direction v_W (in W) rigidly attached to frame `link`:
/// column j - 1 = z_{j-1} x v_W for j <= link, zero after. InputError as point_jacobian.
void direction_jacobian(const RobotModel& model, const KinematicsData& data, int link,
                        const Vec3& v_W, Eigen::Ref<Jacobian3> J);

/// Geometric Jacobian of the nozzle tip frame T: rows 0-2 the linear velocity of its origin
/// (m/rad), rows 3-5 its angular velocity (1/rad), both in W. InputError unless J has n columns.
void tool_jacobian(const RobotModel& model, const KinematicsData& data, Eigen::Ref<Jacobian6> J);

/// Derivative of a tool axis: J = d(R_WT e_T) / d q, column j - 1 = z_{j-1} x (R_WT e_T), for a
/// direction e_T given in the tip frame T (e.g. UnitZ() for the nozzle axis z'). InputError unless
/// J has n columns.
void tool_axis_jacobian(const RobotModel& model, const KinematicsData& data, const Vec3& e_T,
                        Eigen::Ref<Jacobian3> J);

}  // namespace sphereguard
