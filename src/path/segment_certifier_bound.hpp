#pragma once
// Engine code: which motion bound SegmentCertifier inflates its spheres by, and certify_segment
// tests its pieces with (docs/design.md section 6). kAxisDistance and kLeverArms are proofs;
// kHalvedAxisDistance exists for the tests' negative control only (half of a bound that is
// attained, so it is wrong on some motions).
#include "sphereguard/path/segment_check.hpp"

namespace sphereguard {
class SegmentCertifier;
}

namespace sphereguard::internal {

enum class MotionBound {
  kAxisDistance,        ///< sum_j h_j min(rho_ij, D_ij(q_m)): the default
  kLeverArms,           ///< sum_j h_j rho_ij: configuration-independent (the earlier bound)
  kHalvedAxisDistance,  ///< half of kAxisDistance: NOT a bound (tests only)
};

/// Switches `certifier`'s bound for the next checks.
void set_motion_bound(SegmentCertifier& certifier, MotionBound bound);

/// certify_segment with `bound` (certify_segment itself: kAxisDistance, a piece clear by either
/// the lever arms or the axis distances; kLeverArms: by the lever arms alone).
SegmentCheck certify_segment_with(const PoseProblem& problem, const Eigen::MatrixXd& lever_arms,
                                  const Eigen::VectorXd& q_a, const Eigen::VectorXd& q_b,
                                  const SegmentCheckOptions& options, PoseWorkspace& ws,
                                  SegmentWorkspace& buffers, MotionBound bound);

}  // namespace sphereguard::internal
