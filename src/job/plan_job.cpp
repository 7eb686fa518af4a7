#include "sphereguard/job/plan_job.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "sphereguard/robot/sphere_models.hpp"

namespace sphereguard {

namespace {

// The run's scene, robot spheres, certified environment and dynamics limits.
PlanRun prepared_run(const Scene& scene, const PlanJobOptions& options) {
  PlanRun run;
  run.scene = scene;
  run.spheres = robot_spheres_for(scene.robot, options.robot_spheres);
  SpherizeResult environment = certified_environment(scene, run.spheres);
  run.certificate = environment.certificate;
  run.environment = SphereIndex(std::move(environment.spheres));
  run.limits = robot_dynamics_limits(scene.robot);
  return run;
}

// The pose problem over the run's environment, with the scene's pose weights and tolerances.
PoseProblem run_problem(const PlanRun& run) {
  PoseProblem problem{run.scene.robot.model,     run.spheres,
                      run.environment,           run.scene.task.weights,
                      run.scene.task.tolerances, 1.0};
  problem.certified_robot_radius = run.certificate.robot_radius;
  problem.structure = &run.scene.structure;  // names the part a colliding sphere touches
  return problem;
}

// The start and the goal as the motion's rows, without time stamps (nothing planned).
void unplanned_rows(PlanRun& run) {
  run.motion.push_back({run.q_start, "start", 0, -1.0, -1});
  run.motion.push_back({run.q_goal, "goal", 0, -1.0, -1});
}

// Plans run.q_start -> run.q_goal and time-stamps the plan.
void plan_run(PlanRun& run, const PlanJobOptions& options) {
  run.plan = plan_motion(run_problem(run), run.q_start, run.q_goal, options.plan);
  if (!run.plan.solved()) return unplanned_rows(run);
  run.timed = time_parameterize(run.plan.waypoints, run.limits);
  const std::vector<Eigen::VectorXd>& q = run.plan.waypoints;
  for (std::size_t k = 0; k < q.size(); ++k) {
    const char* kind = k == 0 ? "start" : k + 1 == q.size() ? "goal" : "planned";
    run.motion.push_back({q[k], kind, 0, run.timed.t_s[k], 0});
  }
}

}  // namespace

PlanRun run_plan_job(const Scene& scene, const Eigen::VectorXd& q_start,
                     const Eigen::VectorXd& q_goal, const PlanJobOptions& options) {
  PlanRun run = prepared_run(scene, options);
  run.q_start = q_start;
  run.q_goal = q_goal;
  plan_run(run, options);
  return run;
}

PlanRun run_plan_to_target_job(const Scene& scene, const Eigen::VectorXd& q_start,
                               const PathTarget& target, const PlanJobOptions& options) {
  PlanRun run = prepared_run(scene, options);
  run.q_start = q_start;
  run.goal_target = target;
  const PoseProblem problem = run_problem(run);
  TrackOptions pose = options.pose;
  pose.task = scene.task.options;
  std::mt19937 rng(static_cast<std::mt19937::result_type>(options.plan.seed));
  PoseWorkspace ws = make_pose_workspace(problem);
  run.goal_pose =
      solve_waypoint(problem, {target.position, target.normal, pose.task}, q_start, pose, rng, ws);
  run.q_goal = run.goal_pose.q;
  if (run.goal_pose.solved) {
    plan_run(run, options);
    return run;
  }
  char where[160];
  std::snprintf(where, sizeof where,
                "no verified pose aimed at the target (%.4f, %.4f, %.4f) m, "
                "normal (%.3f, %.3f, %.3f): ",
                target.position.x(), target.position.y(), target.position.z(), target.normal.x(),
                target.normal.y(), target.normal.z());
  run.plan.status = PlanStatus::kGoalInvalid;
  run.plan.message = where + run.goal_pose.failure;
  unplanned_rows(run);
  return run;
}

std::string plan_verdict(const PlanRun& run) {
  const MotionPlan& plan = run.plan;
  if (!plan.solved()) {
    return std::string("NOT PLANNED (") + to_string(plan.status) + "): " + plan.message;
  }
  return "SAFE: motion planned, all " + std::to_string(plan.segments.size()) +
         " segments certified collision-free";
}

double plan_min_clearance(const MotionPlan& plan) {
  double clearance = std::numeric_limits<double>::infinity();
  for (const PlannedSegment& s : plan.segments) clearance = std::min(clearance, s.min_clearance);
  return clearance;
}

}  // namespace sphereguard
