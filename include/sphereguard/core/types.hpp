#pragma once
// Basic linear-algebra types. SI units everywhere (m, rad); frames are named in variables (p_WS,
// X_WB).
#include <Eigen/Core>
#include <Eigen/Geometry>

// The public types hold fixed-size Eigen members, whose alignment follows the compiler's vector
// flags (32 bytes with -mavx, 16 without), and dynamic Eigen arrays, whose heap blocks are
// allocated with that alignment (Eigen's own aligned malloc above 16 bytes, plain malloc at 16):
// a VectorXd allocated on one side and freed on the other must agree. EIGEN_MAX_ALIGN_BYTES=16
// fixes both for the library and every consumer (the CMake target exports the definition), so
// layouts and heap blocks agree whatever vector flags either side uses (sphereguard/abi/layout.hpp
// checks the layouts; the consumer test frees library-made objects).
static_assert(EIGEN_MAX_ALIGN_BYTES == 16 && EIGEN_MAX_STATIC_ALIGN_BYTES == 16,
              "sphereguard: compile with -DEIGEN_MAX_ALIGN_BYTES=16 (find_package(sphereguard) and "
              "the sphereguard::sphereguard target add it): the library's public types and their "
              "heap arrays use 16-byte Eigen alignment");

namespace sphereguard {

using Vec3 = Eigen::Vector3d;     ///< 3-vector, metres unless stated otherwise.
using Mat3 = Eigen::Matrix3d;     ///< 3x3 matrix (rotations map a local frame to its parent).
using Pose3 = Eigen::Isometry3d;  ///< Rigid transform X_AB: p_A = X_AB * p_B (m).

}  // namespace sphereguard
