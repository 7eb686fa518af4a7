#pragma once
// Collision-free motion planning in joint space (docs/planning.md): bidirectional RRT-Connect
// whose every edge is certified by the motion bound (SegmentCertifier), then shortcutting and
// waypoint pruning that keep every segment certified.
#include <memory>

#include <Eigen/Core>

#include "sphereguard/plan/motion_plan.hpp"
#include "sphereguard/pose/pose_problem.hpp"

namespace sphereguard {

/// Plans a motion of problem.model from q_start to q_goal (rad, one value per joint) within the
/// joint limits, clear of problem.environment with problem.spheres.
///
/// The direct segment is tried first; otherwise RRT-Connect grows a tree from each end, checking
/// new configurations with collide and new edges with collide probes. Once the trees meet, the
/// path through them is pruned as it is certified (from each kept waypoint the farthest later one
/// whose segment certifies; else the tree edge, certified with SegmentCertifier, and an edge that
/// fails is cut off with its subtree and the search goes on), until a path is certified or the
/// budget (options.time_limit_ms, options.max_iterations) runs out (kTimeout, no waypoints). The
/// path is then shortcut (random pairs of points on it, a shortcut kept only when certified) and
/// pruned again. Every returned segment is certified and its certificate is in
/// MotionPlan::segments. A start or goal outside the limits or in collision gives kStartInvalid /
/// kGoalInvalid naming the joint or the robot sphere.
/// Deterministic for a given options.seed unless a time budget cuts the work short. Each call has
/// its own workspace: calls on one problem may run on several threads at once.
///
/// InputError when q_start or q_goal has the wrong size or a non-finite entry, for bad options
/// (negative or non-finite values, max_iterations < 1, segment depth outside 0..30), for a robot
/// with other than 1..kMaxPoseJoints joints, or when a robot sphere is below
/// problem.certified_robot_radius (nothing could be certified).
/// Each call prepares the checks anew (MotionPlanner keeps them).
MotionPlan plan_motion(const PoseProblem& problem, const Eigen::VectorXd& q_start,
                       const Eigen::VectorXd& q_goal, const PlanOptions& options = {});

/// Certifies a solved plan again against problem.environment by the planner's rule (its waypoints
/// as states, each segment with the SegmentCertifier, options.segment and options.clearance): true,
/// with the new certificates in plan.segments (min_clearance sampled as plan_motion does), when
/// every one holds; false otherwise (and for a plan that is not solved), the plan then left as it
/// was. Its waypoints are never changed. InputError
/// for bad options, as plan_motion.
bool recertify_plan(const PoseProblem& problem, MotionPlan& plan, const PlanOptions& options = {});

namespace plan_detail {
class PlanChecker;
class RrtConnect;
}  // namespace plan_detail

/// plan_motion prepared for one problem: its checks (the float chain of the robot's spheres, the
/// lever arms, the workspace) are built once, for a caller that plans many motions on one problem
/// (the bridge job, the benchmark), and the search's trees and buffers are kept from call to call
/// (a request allocates little more than the plan it returns). plan() gives what plan_motion
/// gives, whatever was planned before. Not thread-safe: one per
/// thread. The problem must outlive it.
class MotionPlanner {
 public:
  /// InputError as plan_motion for the robot and its spheres.
  explicit MotionPlanner(const PoseProblem& problem);
  ~MotionPlanner();
  MotionPlanner(MotionPlanner&&) noexcept;
  MotionPlanner& operator=(MotionPlanner&&) noexcept;

  /// plan_motion(problem, q_start, q_goal, options); InputError as it for the rest.
  MotionPlan plan(const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                  const PlanOptions& options = {});

 private:
  std::unique_ptr<plan_detail::PlanChecker> checker_;
  std::unique_ptr<plan_detail::RrtConnect> search_;  // its trees and buffers kept between calls
};

}  // namespace sphereguard
