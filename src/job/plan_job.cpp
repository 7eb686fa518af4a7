#include "sphereguard/job/plan_job.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "sphereguard/robot/sphere_models.hpp"

namespace sphereguard {

PlanRun run_plan_job(const Scene& scene, const Eigen::VectorXd& q_start,
                     const Eigen::VectorXd& q_goal, const PlanJobOptions& options) {
  PlanRun run;
  run.scene = scene;
  run.spheres = robot_spheres_for(scene.robot, options.robot_spheres);
  SpherizeResult environment = certified_environment(scene, run.spheres);
  run.certificate = environment.certificate;
  run.environment = SphereIndex(std::move(environment.spheres));
  run.q_start = q_start;
  run.q_goal = q_goal;
  PoseProblem problem{run.scene.robot.model, run.spheres, run.environment, {}, {}, 1.0};
  problem.certified_robot_radius = run.certificate.robot_radius;
  problem.structure = &run.scene.structure;  // names the part a colliding sphere touches
  run.plan = plan_motion(problem, q_start, q_goal, options.plan);
  run.limits = robot_dynamics_limits(scene.robot);
  if (run.plan.solved()) {
    run.timed = time_parameterize(run.plan.waypoints, run.limits);
    const std::vector<Eigen::VectorXd>& q = run.plan.waypoints;
    for (std::size_t k = 0; k < q.size(); ++k) {
      const char* kind = k == 0 ? "start" : k + 1 == q.size() ? "goal" : "planned";
      run.motion.push_back({q[k], kind, 0, run.timed.t_s[k], 0});
    }
  } else {
    run.motion.push_back({q_start, "start", 0, -1.0, -1});
    run.motion.push_back({q_goal, "goal", 0, -1.0, -1});
  }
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
