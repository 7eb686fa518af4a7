#include "sphereguard/path/trajectory_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "query/unchecked_queries.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/pose/pose_solver.hpp"
#include "sphereguard/query/queries.hpp"

namespace sphereguard {

namespace {

ConfigurationCheck check_configuration(const PoseProblem& problem, const Eigen::VectorXd& q,
                                       PoseWorkspace& ws) {
  ConfigurationCheck out;
  out.present = true;
  out.joints_in_limits = joints_in_limits(problem.model, q);
  forward_kinematics(problem.model, q, ws.kinematics);
  set_robot_bodies(problem, ws);
  out.collision_free = !internal::collide_unchecked(problem.environment, ws.bodies, {});
  DistanceResult d =
      distance(problem.environment, ws.bodies, DistanceRequest{problem.distance_cutoff});
  out.min_clearance = d.min_clearance;
  out.min_body = d.min_body;
  if (!out.joints_in_limits) {
    out.failure =
        joint_limits_message(problem.model, q, first_joint_outside_limits(problem.model, q));
  }
  if (!out.collision_free) out.failure = collision_message(problem, d.bodies, d.min_clearance);
  out.clearances = std::move(d.bodies);
  return out;
}

}  // namespace

TrajectoryCheck check_trajectory(const PoseProblem& problem,
                                 const std::vector<std::optional<Eigen::VectorXd>>& configurations,
                                 const SegmentCheckOptions& options, double max_joint_step) {
  const int dof = problem.model.num_joints();
  // An empty list has nothing to check: an input error, not an UNSAFE verdict.
  if (configurations.empty()) {
    throw InputError("check_trajectory: no configurations (expected at least one, " +
                     std::to_string(dof) + " joint values each)");
  }
  for (std::size_t i = 0; i < configurations.size(); ++i) {
    if (configurations[i] && configurations[i]->size() != dof) {
      throw InputError("check_trajectory: configuration " + std::to_string(i + 1) + " has " +
                       std::to_string(configurations[i]->size()) + " joint values, expected " +
                       std::to_string(dof));
    }
    // Checked here once, so the per-configuration queries need not.
    if (configurations[i] && !configurations[i]->allFinite()) {
      for (int j = 0; j < dof; ++j) {
        require_finite((*configurations[i])[j], "check_trajectory: configuration " +
                                                    std::to_string(i + 1) + " joint " +
                                                    std::to_string(j + 1));
      }
    }
  }
  PoseWorkspace ws = make_pose_workspace(problem);
  TrajectoryCheck out;
  out.refused = uncertified_robot_sphere(problem.spheres, problem.certified_robot_radius);
  out.step_warnings =
      large_joint_steps(problem.model, configurations, max_joint_step, "configurations");
  for (const auto& q : configurations) {
    out.configurations.push_back(q ? check_configuration(problem, *q, ws) : ConfigurationCheck{});
    const ConfigurationCheck& c = out.configurations.back();
    out.collision_free += c.present && c.collision_free;
    out.in_limits += c.present && c.joints_in_limits;
  }
  const Eigen::MatrixXd lever = sphere_lever_arms(problem.model, problem.spheres);
  for (std::size_t s = 0; s + 1 < configurations.size(); ++s) {
    SegmentVerdict verdict;
    if (configurations[s] && configurations[s + 1]) {
      verdict.checked = true;
      verdict.check =
          certify_segment(problem, lever, *configurations[s], *configurations[s + 1], options, ws);
      out.certified += verdict.check.certified;
    }
    out.segments.push_back(verdict);
  }
  const int n = static_cast<int>(configurations.size());
  out.safe = n > 0 && out.refused.empty() && out.collision_free == n && out.in_limits == n &&
             out.certified == static_cast<int>(out.segments.size());
  return out;
}

// "configuration 66 has no pose": why segment s -> s + 1 was not checked.
std::string segment_unchecked_reason(const TrajectoryCheck& check, std::size_t s) {
  std::string out;
  for (std::size_t i : {s, s + 1}) {
    if (i < check.configurations.size() && !check.configurations[i].present) {
      out += (out.empty() ? "" : ", ") + std::string("configuration ") + std::to_string(i + 1) +
             " has no pose";
    }
  }
  return out;
}

std::string trajectory_verdict(const TrajectoryCheck& check) {
  const std::size_t n = check.configurations.size(), segments = check.segments.size();
  if (check.safe) {
    return "SAFE: all " + std::to_string(n) +
           " configurations collision-free and within the joint limits, all " +
           std::to_string(segments) + " segments certified collision-free";
  }
  std::string first = check.refused;
  for (std::size_t i = 0; i < n && first.empty(); ++i) {
    const ConfigurationCheck& c = check.configurations[i];
    const std::string at = "configuration " + std::to_string(i + 1);
    if (!c.present)
      first = at + " has no pose";
    else if (!c.collision_free || !c.joints_in_limits)
      first = at + ": " + c.failure;
  }
  for (std::size_t s = 0; s < segments && first.empty(); ++s) {
    if (!check.segments[s].check.certified) {
      first = "segment " + std::to_string(s + 1) + " -> " + std::to_string(s + 2) +
              (check.segments[s].checked ? " not certified: " + check.segments[s].check.failure
                                         : " not checked: " + segment_unchecked_reason(check, s));
    }
  }
  const int present =
      static_cast<int>(std::count_if(check.configurations.begin(), check.configurations.end(),
                                     [](const ConfigurationCheck& c) { return c.present; }));
  return "UNSAFE: " + std::to_string(check.collision_free) + "/" + std::to_string(n) +
         " configurations collision-free (" + std::to_string(present) + " present), " +
         std::to_string(check.in_limits) + "/" + std::to_string(n) + " within the limits, " +
         std::to_string(check.certified) + "/" + std::to_string(segments) +
         " segments certified; first: " + (first.empty() ? "an empty trajectory" : first);
}

}  // namespace sphereguard
