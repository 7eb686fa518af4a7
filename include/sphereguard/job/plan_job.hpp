#pragma once
// `sphereguard plan` as a job: the certified environment of a scene, one planned motion between
// two configurations and its time stamps, kept for the outputs and the report.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/path/path_tracker.hpp"
#include "sphereguard/path/surface_path.hpp"

namespace sphereguard {

/// Settings of run_plan_job.
struct PlanJobOptions {
  /// Sphere model instead of the scene's (robot_spheres_for); nullopt = the scene's choice.
  std::optional<SphereModel> robot_spheres;
  PlanOptions plan;
  /// The goal pose's solve in run_plan_to_target_job (restarts, solver settings); its task is
  /// replaced by the scene's task.options (stand-off and cone) and its seed by plan.seed.
  TrackOptions pose;
};

/// One planned motion and what it was planned in.
struct PlanRun {
  Scene scene;
  RobotSpheres spheres;
  SafetyCertificate certificate;
  SphereIndex environment;
  Eigen::VectorXd q_start, q_goal;  ///< rad
  MotionPlan plan;
  JointDynamicsLimits limits;  ///< the robot's (robot_dynamics_limits)
  TimedPath timed;             ///< the plan's time stamps; empty unless the plan is solved
  /// The motion as rows: "start", "planned" (planned = 0), "goal" with their time stamps; the
  /// start and the goal only (t_s -1) when the plan is not solved.
  std::vector<MotionRow> motion;
  /// run_plan_to_target_job's target (W) and the solve of the goal pose aimed at it (q_goal is its
  /// q when solved); nullopt and empty for run_plan_job.
  std::optional<PathTarget> goal_target;
  WaypointResult goal_pose;
};

/// Spherizes the scene (InputError when its environment is not certified safe), plans q_start ->
/// q_goal (rad) and time-stamps the plan.
PlanRun run_plan_job(const Scene& scene, const Eigen::VectorXd& q_start,
                     const Eigen::VectorXd& q_goal, const PlanJobOptions& options);

/// The goal is a verified pose of the nozzle aimed at `target` (W: a surface point and its outward
/// normal; the scene's task stand-off, cone, pose weights and tolerances): solved warm-started
/// from q_start, then from options.pose.restarts more seeds (drawn from options.plan.seed), and
/// reported as the turn equivalent nearest q_start; then planned as run_plan_job does. When no pose
/// verifies, nothing is planned: plan.status is kGoalInvalid and plan.message names the target and
/// why its best pose failed.
PlanRun run_plan_to_target_job(const Scene& scene, const Eigen::VectorXd& q_start,
                               const PathTarget& target, const PlanJobOptions& options);

/// One line: "SAFE: ..." (planned, every segment certified) or "NOT PLANNED (status): message".
std::string plan_verdict(const PlanRun& run);

/// The smallest min_clearance over the plan's segments (m); +infinity without segments.
double plan_min_clearance(const MotionPlan& plan);

}  // namespace sphereguard
