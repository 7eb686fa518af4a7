#pragma once
// Basic linear-algebra types. SI units everywhere (m, rad); frames are named in variables (p_WS,
// X_WB).
#include <Eigen/Core>
#include <Eigen/Geometry>

// The public types hold fixed-size Eigen members, whose alignment follows the compiler's vector
// flags (32 bytes with -mavx, 16 without), and dynamic Eigen arrays, whose heap blocks Eigen
// allocates with its own over-aligned malloc under AVX (a pointer into a larger block) and with
// plain malloc otherwise: a VectorXd made on one side and freed on the other must agree on both.
// EIGEN_MAX_ALIGN_BYTES=16 fixes the layouts and the alignment Eigen assumes; with
// EIGEN_MALLOC_ALREADY_ALIGNED=1 every heap block is plain malloc (16-byte aligned on 64-bit glibc,
// all Eigen then assumes). The CMake target exports both, so layouts and heap blocks agree whatever
// vector flags either side uses (sphereguard/abi/layout.hpp checks the layouts; the consumer test
// frees library-made objects in a consumer built without AVX).
static_assert(
    EIGEN_MAX_ALIGN_BYTES == 16 && EIGEN_MAX_STATIC_ALIGN_BYTES == 16 &&
        EIGEN_MALLOC_ALREADY_ALIGNED == 1,
    "sphereguard: compile with -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MALLOC_ALREADY_ALIGNED=1 "
    "(find_package(sphereguard) and the sphereguard::sphereguard target add them): the "
    "library's public types and their heap arrays use 16-byte Eigen alignment");

namespace sphereguard {

using Vec3 = Eigen::Vector3d;     ///< 3-vector, metres unless stated otherwise.
using Mat3 = Eigen::Matrix3d;     ///< 3x3 matrix (rotations map a local frame to its parent).
using Pose3 = Eigen::Isometry3d;  ///< Rigid transform X_AB: p_A = X_AB * p_B (m).

}  // namespace sphereguard
