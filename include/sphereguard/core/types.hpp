#pragma once
// Basic linear-algebra types. SI units everywhere (m, rad); frames are named in variables (p_WS, X_WB).
#include <Eigen/Core>

namespace sphereguard {

using Vec3 = Eigen::Vector3d;  ///< 3-vector, metres unless stated otherwise.
using Mat3 = Eigen::Matrix3d;  ///< 3x3 matrix (rotations map a local frame to its parent).

}  // namespace sphereguard
