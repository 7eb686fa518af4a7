#pragma once
// What a motion planning request asks for (PlanOptions) and what it returns (MotionPlan): joint
// waypoints whose straight joint-space segments are each certified collision-free by the motion
// bound of docs/design.md section 6, with one certificate per segment (docs/planning.md).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/path/segment_check.hpp"

namespace sphereguard {

/// Settings of plan_motion. Lengths in metres, joint values in radians, times in milliseconds.
struct PlanOptions {
  std::uint64_t seed = 1;  ///< seeds the sampler: the same seed gives the same plan
  /// Wall-clock budget of the search (ms, > 0): past it the plan ends in PlanStatus::kTimeout. The
  /// only time-dependent branch of the planner (with shortcut_time_limit_ms).
  double time_limit_ms = 100.0;
  int max_iterations = 100000;  ///< samples drawn by the search at most (>= 1), then kTimeout
  /// Largest move of any one joint per tree extension (rad, > 0). An edge is certified as a whole
  /// (the check bisects as needed), so this bounds how far one edge reaches into unexplored space;
  /// it is not a collision-check resolution.
  double step = 1.0;
  /// Random shortcut attempts on a found path (>= 0), each between two different segments; only
  /// shortcuts that shorten the path by at least shortcut_min_gain of its length are tried. (20
  /// before 2026-12-24 evening, when an attempt could draw the same segment twice and do nothing.)
  int shortcut_iterations = 12;
  /// Smallest gain a shortcut must bring to be tried, as a fraction of the path's length (0..1):
  /// a certified shortcut costs about as much as the search's whole path, whatever it gains.
  double shortcut_min_gain = 0.05;
  /// Smallest gain a pruning step must bring to be tried, as a fraction of the path's length
  /// (0..1): after the shortcuts, a waypoint is skipped only when that shortens the path by at
  /// least this much and the straight segment is certified (0: every skip is tried).
  double prune_min_gain = 0.02;
  /// Wall-clock budget of the shortcutting (ms, >= 0); a plan is returned whatever it cuts short.
  double shortcut_time_limit_ms = 20.0;
  /// Every configuration of every returned motion keeps every robot sphere at least this far from
  /// every environment sphere (m, >= 0): states are checked with collide padded by it, segments are
  /// certified with the robot spheres inflated by it on top of the motion bound (docs/planning.md).
  double clearance = 0.0;
  SegmentCheckOptions segment;  ///< depth limit and margin of every segment check
  /// A new tree edge is checked with collide at evenly spaced points on it, at most this far apart
  /// per joint (rad, >= 0; 0 = none), and an edge with a colliding point is not added. A speed
  /// heuristic only: what is returned is certified. The points are dyadic (halvings of the edge):
  /// a full step of 1 rad gets 3 probes 0.25 rad apart (0.2 rad gave 7, 0.125 rad apart).
  double probe_step = 0.25;
};

/// How a planning request ended.
enum class PlanStatus {
  kSolved,        ///< waypoints found; every segment certified
  kTimeout,       ///< no certified path within the time or iteration budget (no waypoints)
  kStartInvalid,  ///< the start is outside the joint limits or in collision (message says which)
  kGoalInvalid,   ///< the goal is outside the joint limits or in collision (message says which)
};

/// "solved", "timeout", "start_invalid", "goal_invalid".
const char* to_string(PlanStatus status);

/// The certificate of one returned segment (SegmentCertifier's outcome, certified by
/// construction).
struct PlannedSegment {
  /// Smallest robot-sphere clearance at the segment's two ends and its midpoint (m, double forward
  /// kinematics and distance), measured once the plan is found: a sample of the segment, not a
  /// lower bound (the bound guarantees PlanOptions::clearance everywhere). NaN while the planner
  /// holds it unmeasured.
  double min_clearance = 0.0;
  int sub_segments = 0;  ///< pieces the check certified
  int evaluations = 0;   ///< configurations the check tested
  int depth = 0;         ///< deepest piece tested (2^-depth of the segment)
};

/// The result of plan_motion.
struct MotionPlan {
  PlanStatus status = PlanStatus::kTimeout;
  /// Configurations (rad, one entry per joint), start first and goal last; the motion is the
  /// straight joint-space segment between each consecutive pair. Empty unless kSolved.
  std::vector<Eigen::VectorXd> waypoints;
  /// segments[k] certifies waypoints[k] -> waypoints[k + 1] (waypoints.size() - 1 entries).
  std::vector<PlannedSegment> segments;
  /// One line: for kStartInvalid / kGoalInvalid the joint outside its limits, or the robot sphere
  /// (index, name, link) in collision with its clearance and what it touches; for kTimeout the
  /// budget that ran out; for kSolved a summary.
  std::string message;
  int invalid_joint = -1;   ///< 0-based joint outside its limits (start/goal invalid), else -1
  int invalid_sphere = -1;  ///< 0-based robot sphere in collision (start/goal invalid), else -1
  double invalid_clearance = 0.0;  ///< that sphere's clearance (m), when invalid_sphere >= 0
  double plan_ms = 0.0;            ///< validation, direct segment and search
  double shortcut_ms = 0.0;        ///< shortcutting and waypoint pruning
  double total_ms = 0.0;           ///< the whole call
  int iterations = 0;              ///< samples drawn by the search
  int tree_nodes = 0;              ///< configurations in both trees at the end of the search
  int states_checked = 0;          ///< configurations checked with collide
  int segments_checked = 0;        ///< segment checks (search, shortcutting, pruning)
  std::int64_t evaluations = 0;    ///< configurations tested by all segment checks
  double length = 0.0;  ///< joint-space length: sum of |waypoints[k + 1] - waypoints[k]| (rad)

  bool solved() const { return status == PlanStatus::kSolved; }
};

/// sum_k |waypoints[k + 1] - waypoints[k]| (rad, Euclidean in joint space); 0 for fewer than two.
double joint_path_length(const std::vector<Eigen::VectorXd>& waypoints);

}  // namespace sphereguard
