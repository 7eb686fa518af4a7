#pragma once
// Checks a given joint trajectory (from any planner): every configuration against the environment
// and the joint limits, and the straight joint-space motion between neighbours (docs/design.md
// section 6). Nothing is solved or changed.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/path/joint_steps.hpp"
#include "sphereguard/path/segment_check.hpp"
#include "sphereguard/pose/pose_problem.hpp"

namespace sphereguard {

/// One configuration of the trajectory.
struct ConfigurationCheck {
  bool present = false;           ///< false: the trajectory has no pose here (never checked)
  bool joints_in_limits = false;  ///< every joint within [min, max]
  bool collision_free = false;    ///< collide() of the robot spheres is false
  double min_clearance = 0.0;     ///< smallest robot-sphere clearance (m), up to the cutoff
  int min_body = -1;              ///< the robot sphere with it
  std::vector<SphereClearance> clearances;  ///< one per robot sphere
  std::string failure;  ///< why it fails: the joint outside its limits, or what collides with what
};

/// The motion from configuration s to s + 1.
struct SegmentVerdict {
  bool checked = false;  ///< both ends present, so the segment was certified or refuted
  SegmentCheck check;
};

/// The whole trajectory; `safe` only when every configuration is present, in its limits and
/// collision-free and every segment is certified.
struct TrajectoryCheck {
  std::vector<ConfigurationCheck> configurations;
  std::vector<SegmentVerdict> segments;
  int collision_free = 0;  ///< present, collision-free configurations
  int in_limits = 0;       ///< present configurations inside the joint limits
  int certified = 0;       ///< certified segments
  /// Set when nothing can be certified: a robot sphere below problem.certified_robot_radius.
  std::string refused;
  std::vector<JointStepWarning> step_warnings;  ///< joint steps above the bound (not failures)
  bool safe = false;
};

/// Checks `configurations` (rad; nullopt = missing) with problem's robot, spheres and environment
/// (distances exact to problem.distance_cutoff), warning of joint steps above max_joint_step (rad).
/// InputError if the list is empty or a configuration has the wrong size.
TrajectoryCheck check_trajectory(const PoseProblem& problem,
                                 const std::vector<std::optional<Eigen::VectorXd>>& configurations,
                                 const SegmentCheckOptions& options = {},
                                 double max_joint_step = kDefaultMaxJointStep);

/// One line: "SAFE: ..." or "UNSAFE: ..." with the counts of what failed and the first failure.
std::string trajectory_verdict(const TrajectoryCheck& check);

/// Why segment s -> s + 1 was not checked ("configuration 66 has no pose"); "" when both ends
/// have a configuration.
std::string segment_unchecked_reason(const TrajectoryCheck& check, std::size_t s);

}  // namespace sphereguard
