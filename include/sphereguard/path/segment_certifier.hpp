#pragma once
// The fast certified segment check (docs/planning.md, "The segment check"): the motion bound of
// certify_segment decided with boolean collide on inflated robot spheres instead of distance
// queries, 8 configurations at a time in the float block kinematics. Over a piece of the segment
// with midpoint q_m and half joint moves h_j, robot sphere i's centre stays within
// M_i = sum_j h_j D_ij of its place at q_m (D_ij: its distance from joint j's axis at q_m, at most
// the lever arm rho_ij; docs/design.md section 6), so the piece is free for sphere i when
// sphere i, inflated by M_i and the clearance, collides with nothing at q_m. Pieces that fail are
// split in two, coarse to fine.
#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "sphereguard/path/segment_check.hpp"
#include "sphereguard/pose/pose_problem.hpp"

namespace sphereguard {

class SegmentCertifier;
namespace internal {
enum class MotionBound;
void set_motion_bound(SegmentCertifier& certifier, MotionBound bound);
}  // namespace internal

/// Certifies straight joint-space segments against one problem's environment with the inflated
/// collide test; prepared once (the float chain, the lever arms, the reaches, the buffers) and then
/// allocation-free per segment once its buffers have grown. Not thread-safe: one per thread. The
/// problem must outlive it.
///
/// Guarantee: a certified segment q_a -> q_b keeps every robot sphere more than `clearance` from
/// every environment sphere at every configuration of the segment (the same statement as
/// certify_segment's certificate with margin 2 clearance), given the exact double forward
/// kinematics: each inflated test is collide_configurations' test, widened by the index's rounding
/// allowance and the float kinematics' error bound. SegmentCheck::min_clearance is not measured
/// (NaN): the check never computes a distance. Use certify_segment where clearances are wanted.
class SegmentCertifier {
 public:
  /// InputError for a robot with other than 1..kMaxPoseJoints joints, for an invalid model or
  /// spheres (as BatchRobot), for a negative or non-finite clearance (m) or options.margin (m), or
  /// options.max_depth outside 0..30.
  SegmentCertifier(const PoseProblem& problem, const SegmentCheckOptions& options = {},
                   double clearance = 0.0);
  ~SegmentCertifier();
  SegmentCertifier(SegmentCertifier&&) noexcept;
  SegmentCertifier& operator=(SegmentCertifier&&) noexcept;

  /// New options and clearance (m) for the next checks (InputError as the constructor), without
  /// preparing the robot again.
  void set_options(const SegmentCheckOptions& options, double clearance);

  /// Whether a refused segment's SegmentCheck::failure says why (true by default). With false it
  /// stays empty and the check saves formatting the message; the verdict is the same.
  void set_explain_failures(bool explain);

  /// Certifies q_a -> q_b (rad, one value per joint, finite, |q| <= 1e6). Refused (not certified,
  /// nothing evaluated) when a robot sphere is below problem.certified_robot_radius. evaluations:
  /// configurations tested; sub_segments: pieces certified; depth: the deepest piece tested (a
  /// piece of depth d is 2^-d of the segment). A piece whose midpoint collides without inflation
  /// ends the check at once (not certified, failure says so). The certificate is the same for
  /// q_b -> q_a: the pieces' midpoints are (1 - t) q_a + t q_b with dyadic t.
  SegmentCheck certify(const Eigen::VectorXd& q_a, const Eigen::VectorXd& q_b);

  /// True when no robot sphere at q (rad) is within `clearance` of the environment: the same test
  /// without inflation (collide_configurations' answer, padded by the clearance).
  bool state_valid(const Eigen::VectorXd& q);

  /// state_valid for `count` configurations (rows of a row-major array, count * n values), in
  /// order: the index of the first invalid one, or -1 when all are valid. Stops at the first
  /// invalid block of 8.
  int first_invalid(const double* rows, int count);

  /// rho_ij (sphere_lever_arms) of the problem's robot.
  const Eigen::MatrixXd& lever_arms() const;

 private:
  friend void internal::set_motion_bound(SegmentCertifier&, internal::MotionBound);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sphereguard
