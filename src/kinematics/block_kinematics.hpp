#pragma once
// Engine code: forward kinematics of points fixed to the links (robot sphere centres) for blocks
// of 8 configurations at once, one configuration per float lane (structure of arrays over
// configurations). The chain's constants are computed in double once per model and rounded to
// float; per block only the angles enter. block_points (block_kinematics_kernel.cpp) is the SIMD
// kernel and uses nothing but simd/float8.hpp; it is compiled once per instruction set and called
// through kernels().block_points (simd/kernels.hpp); points_reference is the scalar reference of
// the same arithmetic, one configuration at a time.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "sphereguard/core/types.hpp"
#include "sphereguard/kinematics/robot_model.hpp"

namespace sphereguard::internal {

/// Configurations per block (float lanes).
inline constexpr int kBlockLanes = 8;

/// A frame as floats: rotation columns x, y, z then the origin (12 values), in some frame O (m).
using FloatFrame = std::array<float, 12>;

/// The per-model constants of block forward kinematics. The frame after joint k + 1 (0-based k) is
/// J_k Rz(theta_k) X_JL,k, with J_k the joint frame of joint k (J_0 = X_WB X_PJ,0; J_{k+1} = J_k
/// Rz(theta_k) step_k, step_k = X_JL,k X_PJ,k+1). A point on link k + 1 is stored in the rotated
/// joint frame of joint k (X_JL,k c_L), so it is placed with one product after the rotation.
struct BlockChain {
  int joints = 0;
  std::vector<double> offset;       ///< per joint: theta = q + offset (rad)
  std::vector<FloatFrame> step;     ///< per joint but the last: X_JL,k X_PJ,k+1, rounded
  std::vector<double> step_length;  ///< |translation of step_k| (m), for the error bound
  Eigen::Isometry3d X_WJ0 = Eigen::Isometry3d::Identity();  ///< joint 1's frame in W (double)
  /// Points on links >= 1, grouped by joint: those of joint k (on link k + 1) are point_first[k] ..
  /// point_first[k + 1] - 1 (size joints + 1).
  std::vector<std::uint32_t> point_first;
  std::vector<float> point_v;             ///< 3 per point: X_JL,k c_L (m), rounded
  std::vector<double> point_length;       ///< |X_JL,k c_L| (m)
  std::vector<std::uint32_t> point_slot;  ///< output slot of each point (its input order)
  std::vector<Vec3> base_points_W;        ///< points on link 0 (the base), in W (double)
  std::vector<std::uint32_t> base_slot;   ///< their output slots
  std::size_t slots = 0;                  ///< points in all
};

/// The constants for points (link, p_L) on `model` (links 0..n, p_L in the link frame, m). The
/// model must be valid (validate_robot_model) and every link in [0, n].
BlockChain make_block_chain(const RobotModel& model, std::span<const int> links,
                            std::span<const Vec3> points_L);

/// A chain placed in an output frame O (axes of W, origin o_W): the first joint frame and the
/// base points in O as floats, and a bound on the float error of every slot.
struct PlacedChain {
  FloatFrame J0{};                 ///< J_0 in O
  std::vector<float> base_points;  ///< 3 per base point, in O (m)
  Vec3 origin_W = Vec3::Zero();    ///< o (m, W)
  /// Per slot: a bound (m) on |computed - exact| of the point in O for any angles, from the float
  /// rounding of the constants, of sin and cos and of every product (block_kinematics.cpp).
  std::vector<double> error_bound;
};

/// `chain` placed in the frame with origin origin_W (m, W).
PlacedChain place_chain(const BlockChain& chain, const Vec3& origin_W);

/// The angles of up to 8 configurations (rows of `q`, chain.joints values each, rad) as the kernel
/// takes them: per joint and lane theta = q + offset = k pi/2 + r with |r| <= pi/4, r rounded to
/// float, and sin(theta) = a sin(r) + b cos(r), cos(theta) = a cos(r) - b sin(r) (a, b in {-1, 0,
/// 1}). Arrays [joints][8]; lanes past `count` repeat the last configuration. Finite |q| <= 1e6.
/// This is the scalar form; kernels().block_angles (simd/kernels.hpp) reduces the 8 lanes of a
/// joint in one SIMD step with the same bits (the reduction is simd::quarter_turns).
void block_angles(const BlockChain& chain, const double* q, std::size_t count, float* r, float* a,
                  float* b);

// The SIMD kernel, kernels().block_points(chain, placed, r, a, b, out) (simd/kernels.hpp): every
// point of 8 configurations in O, written to out[(slot * 3 + axis) * 8 + lane] (m); r, a, b from
// block_angles.

// The SIMD kernel kernels().axis_distances(point, axes, joints, out) (simd/kernels.hpp): for the
// point of one slot of a block (point[axis * 8 + lane]) and the block output `axes` of a chain of
// two points per joint (the joint frame's origin o_j, then o_j plus its unit z axis), out[j * 8 +
// lane] = |(u_j - o_j) x (p - o_j)| in float for j < joints: the point's distance from joint j's
// axis, to within 12 float epsilons of |u - o| |p - o| of the same expression in exact arithmetic
// (SegmentCertifier's error bound, docs/design.md section 6).

/// Scalar reference of block_points for one configuration (chain.joints angles, rad): the same
/// float arithmetic one lane at a time; out[slot * 3 + axis] in O (m).
void points_reference(const BlockChain& chain, const PlacedChain& placed, const double* q,
                      float* out);

/// sin and cos of r (|r| <= pi/4) in float: the polynomials both kernels use (error <= 4 float
/// epsilons, block_kinematics_test checks it).
inline void sincos_poly(float r, float& s, float& c) {
  const float z = r * r;
  s = r + r * z * (-1.6666654611e-1f + z * (8.3321608736e-3f + z * -1.9515295891e-4f));
  c = 1.0f - 0.5f * z +
      z * z * (4.166664568298827e-2f + z * (-1.388731625493765e-3f + z * 2.443315711809948e-5f));
}

}  // namespace sphereguard::internal
