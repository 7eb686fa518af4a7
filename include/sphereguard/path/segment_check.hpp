#pragma once
// Certified collision checks of joint-space motion (docs/design.md section 6): along a straight
// joint-space segment a robot sphere centre moves at most L_i = sum_j |dq_j| rho_ij, and at most
// t M_i from the start (M_i = sum_j |dq_j| D_ij, D_ij its distance from joint j's axis there; the
// same from the end), so the segment is collision-free when c_a + c_b > L_i or c_a / M_a + c_b /
// M_b > 1 for every sphere; otherwise it is bisected.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/pose/pose_problem.hpp"

namespace sphereguard {

/// rho_ij (m): a configuration-independent bound on the distance from joint j's axis to robot
/// sphere i's centre (the lengths of the fixed transforms X_JL, X_PJ from joint j to the sphere's
/// link, sqrt(a^2 + d^2) per DH joint, plus the centre's offset); zero when joint j does not move
/// sphere i. Rows: spheres; columns: joints.
Eigen::MatrixXd sphere_lever_arms(const RobotModel& model, const RobotSpheres& spheres);

/// Settings of a segment certification.
struct SegmentCheckOptions {
  int max_depth = 12;    ///< bisection depth limit (2^12 sub-segments at most)
  double margin = 1e-6;  ///< demanded slack in the bounds (m), absorbs float rounding
};

/// Outcome of certifying one segment.
struct SegmentCheck {
  bool certified = false;  ///< every sub-segment satisfied the motion bound
  int evaluations = 0;     ///< configurations whose clearances were queried (ends included)
  int sub_segments = 0;    ///< certified sub-segments
  int depth = 0;           ///< deepest bisection used
  /// Smallest robot-sphere clearance at the checked configurations (m); NaN from SegmentCertifier,
  /// which measures none.
  double min_clearance = 0;
  std::string failure;  ///< why it is not certified; empty when certified
};

/// Certifies the straight joint-space motion q_a -> q_b against problem.environment. Refused (not
/// certified, nothing evaluated) when a robot sphere is below problem.certified_robot_radius.
SegmentCheck certify_segment(const PoseProblem& problem, const Eigen::MatrixXd& lever_arms,
                             const Eigen::VectorXd& q_a, const Eigen::VectorXd& q_b,
                             const SegmentCheckOptions& options, PoseWorkspace& ws);

/// certify_segment's buffers (configurations and clearances per bisection depth, the reaches):
/// kept by a caller that certifies many segments, so that a check allocates nothing once they
/// have grown to the robot's size and the depth used.
struct SegmentWorkspace {
  std::vector<Eigen::VectorXd> q, c;  ///< [depth]: a bisection midpoint (rad), its clearances (m)
  std::vector<Eigen::MatrixXd> axis;  ///< [depth]: its centres' distances from the joint axes (m)
  Eigen::VectorXd c_a, c_b;           ///< clearances at the ends (m)
  Eigen::MatrixXd axis_a, axis_b;     ///< the ends' axis distances (m, spheres x joints)
  Eigen::VectorXd dq, reach;          ///< |q_b - q_a| of a sub-segment (rad), L_i (m)
  Eigen::VectorXd reach_a, reach_b;   ///< M_i from either end (m)
};

/// certify_segment with the caller's buffers: the same check, the same result.
SegmentCheck certify_segment(const PoseProblem& problem, const Eigen::MatrixXd& lever_arms,
                             const Eigen::VectorXd& q_a, const Eigen::VectorXd& q_b,
                             const SegmentCheckOptions& options, PoseWorkspace& ws,
                             SegmentWorkspace& buffers);

}  // namespace sphereguard
