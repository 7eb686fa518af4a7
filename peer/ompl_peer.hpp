#pragma once
// The OMPL peer of `sphereguard bench --plan` (issue 14, docs/planning.md "Benchmark"): OMPL 1.5's
// RRTConnect in the Denso's joint space with plan_motion's state check (collide on the float block
// kinematics) as its state validity checker, and as its motion validator either (a) OMPL's default
// DiscreteMotionValidator (states every longest-valid-segment length along a motion) or (b)
// plan_motion's certified segment check (SegmentCertifier). Only
// ompl_peer.cpp includes OMPL (and with it Boost): this interface holds no OMPL type.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/path/segment_check.hpp"
#include "sphereguard/pose/pose_problem.hpp"

namespace sphereguard::peer {

/// OMPL's version string ("1.5.2").
std::string ompl_version();

/// How OMPL checks the motion between two states.
enum class OmplMotionCheck {
  kDiscrete,   ///< (a) ompl::base::DiscreteMotionValidator, OMPL's default
  kCertified,  ///< (b) SegmentCertifier (the motion bound, inflated collide tests): a motion is
               ///< valid when certified
  kNone,       ///< (c) every state and motion valid, nothing checked: OMPL's own time per
               ///< request, the floor under (a) and (b); its paths are not collision-free
};

/// Settings of OmplPlanner. Lengths in metres, joint values in radians, times in milliseconds.
struct OmplOptions {
  OmplMotionCheck motion = OmplMotionCheck::kDiscrete;
  /// Every configuration OMPL checks keeps every robot sphere more than this from the environment
  /// (collide padded by it, m >= 0); certified motions keep it too, as in plan_motion
  /// (PlanOptions::clearance).
  double clearance = 0.0;
  SegmentCheckOptions segment;  ///< of (b)'s SegmentCertifier
  /// RRTConnect's range (rad, joint-space distance); 0 = OMPL's default (0.2 of the space's
  /// maximum extent).
  double range = 0.0;
  /// The space's longest valid segment as a fraction of its maximum extent, the resolution of (a);
  /// 0 = OMPL's default (0.01).
  double longest_valid_segment_fraction = 0.0;
};

/// The outcome of one OMPL planning request.
struct OmplPlan {
  bool solved = false;  ///< an exact solution (approximate ones do not count)
  /// The states of the solution path, start first and goal last (rad); the motion between
  /// consecutive states is the straight joint-space segment (RealVectorStateSpace interpolation).
  std::vector<Eigen::VectorXd> waypoints;
  double plan_ms = 0.0;              ///< the whole ompl::geometric::SimpleSetup::solve call
  std::int64_t states_checked = 0;   ///< state validity checks (collide calls)
  std::int64_t motions_checked = 0;  ///< motion validator calls
};

/// RRTConnect on one problem's robot and environment, within the joint limits. Not thread-safe;
/// one instance per thread. OMPL's random numbers are seeded once per process (the first
/// seed_ompl call, or 1 when a planner is made first).
class OmplPlanner {
 public:
  /// InputError for a robot with other than 1..kMaxPoseJoints joints or a bad option.
  OmplPlanner(const PoseProblem& problem, const OmplOptions& options);
  ~OmplPlanner();
  OmplPlanner(const OmplPlanner&) = delete;
  OmplPlanner& operator=(const OmplPlanner&) = delete;

  /// Plans from q_start to q_goal (rad) within `time_limit_ms` (> 0). The planner's data is
  /// cleared first: every call is a fresh query. InputError for a wrong size.
  OmplPlan plan(const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                double time_limit_ms);

  /// The joint-space length (rad) below which (a) does not check inside a motion: the space's
  /// longest valid segment (fraction of its maximum extent).
  double longest_valid_segment() const;
  /// RRTConnect's range in use (rad).
  double range() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Seeds OMPL's random numbers (ompl::RNG::setSeed) if nothing has seeded them yet in this process;
/// returns the seed in use.
std::uint64_t seed_ompl(std::uint64_t seed);

}  // namespace sphereguard::peer
