#pragma once
// Basic linear-algebra types. SI units everywhere (m, rad); frames are named in variables (p_WS,
// X_WB).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sphereguard {

using Vec3 = Eigen::Vector3d;     ///< 3-vector, metres unless stated otherwise.
using Mat3 = Eigen::Matrix3d;     ///< 3x3 matrix (rotations map a local frame to its parent).
using Pose3 = Eigen::Isometry3d;  ///< Rigid transform X_AB: p_A = X_AB * p_B (m).

}  // namespace sphereguard
