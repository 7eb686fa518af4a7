#pragma once
// Engine code: which motion bound SegmentCertifier inflates its spheres by (docs/design.md section
// 6). kAxisDistance and kLeverArms are proofs; kHalvedAxisDistance exists for the tests' negative
// control only (half of a bound that is attained, so it is wrong on some motions).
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

}  // namespace sphereguard::internal
