#include "sphereguard/path/trajectory_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "sphereguard/core/error.hpp"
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
  out.collision_free = !collide(problem.environment, ws.bodies);
  DistanceResult d =
      distance(problem.environment, ws.bodies, DistanceRequest{problem.distance_cutoff});
  out.min_clearance = d.min_clearance;
  out.min_body = d.min_body;
  out.clearances = std::move(d.bodies);
  return out;
}

}  // namespace

TrajectoryCheck check_trajectory(const PoseProblem& problem,
                                 const std::vector<std::optional<Eigen::VectorXd>>& configurations,
                                 const SegmentCheckOptions& options) {
  const int dof = problem.model.num_joints();
  for (std::size_t i = 0; i < configurations.size(); ++i) {
    if (configurations[i] && configurations[i]->size() != dof) {
      throw InputError("check_trajectory: configuration " + std::to_string(i + 1) + " has " +
                       std::to_string(configurations[i]->size()) + " joint values, expected " +
                       std::to_string(dof));
    }
  }
  PoseWorkspace ws = make_pose_workspace(problem);
  TrajectoryCheck out;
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
  out.safe = n > 0 && out.collision_free == n && out.in_limits == n &&
             out.certified == static_cast<int>(out.segments.size());
  return out;
}

std::string trajectory_verdict(const TrajectoryCheck& check) {
  const std::size_t n = check.configurations.size(), segments = check.segments.size();
  if (check.safe) {
    return "SAFE: all " + std::to_string(n) +
           " configurations collision-free and within the joint limits, all " +
           std::to_string(segments) + " segments certified collision-free";
  }
  std::string first;
  for (std::size_t i = 0; i < n && first.empty(); ++i) {
    const ConfigurationCheck& c = check.configurations[i];
    const std::string at = "configuration " + std::to_string(i + 1);
    if (!c.present)
      first = at + " has no pose";
    else if (!c.collision_free)
      first = at + " collides";
    else if (!c.joints_in_limits)
      first = at + " is outside the joint limits";
  }
  for (std::size_t s = 0; s < segments && first.empty(); ++s) {
    if (!check.segments[s].check.certified) {
      first = "segment " + std::to_string(s + 1) + " -> " + std::to_string(s + 2) +
              (check.segments[s].checked ? " not certified" : " not checked");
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

nlohmann::json trajectory_check_json(const TrajectoryCheck& check, const RobotSpheres& spheres) {
  nlohmann::json configurations = nlohmann::json::array();
  double best = std::numeric_limits<double>::infinity();
  nlohmann::json where = nullptr;
  for (std::size_t i = 0; i < check.configurations.size(); ++i) {
    const ConfigurationCheck& c = check.configurations[i];
    nlohmann::json entry = {{"configuration", i + 1}, {"present", c.present}};
    if (c.present) {
      const std::string sphere =
          c.min_body >= 0 ? spheres.spheres[static_cast<std::size_t>(c.min_body)].name : "";
      entry["joints_in_limits"] = c.joints_in_limits;
      entry["collision_free"] = c.collision_free;
      entry["min_clearance_m"] = c.min_clearance;
      entry["min_sphere"] = sphere;
      if (c.min_clearance < best) {
        best = c.min_clearance;
        where = {{"configuration", i + 1}, {"sphere", sphere}};
      }
    }
    configurations.push_back(entry);
  }
  nlohmann::json segments = nlohmann::json::array();
  for (std::size_t s = 0; s < check.segments.size(); ++s) {
    const SegmentVerdict& v = check.segments[s];
    nlohmann::json entry = {
        {"from", s + 1}, {"to", s + 2}, {"checked", v.checked}, {"certified", v.check.certified}};
    if (v.checked) {
      entry["min_clearance_m"] = v.check.min_clearance;
      entry["sub_segments"] = v.check.sub_segments;
      entry["evaluations"] = v.check.evaluations;
    }
    segments.push_back(entry);
  }
  return {{"configurations", check.configurations.size()},
          {"collision_free", check.collision_free},
          {"joints_in_limits", check.in_limits},
          {"segments", check.segments.size()},
          {"segments_certified", check.certified},
          {"min_clearance_m", std::isfinite(best) ? nlohmann::json(best) : nlohmann::json()},
          {"min_clearance_at", where},
          {"safe", check.safe},
          {"verdict", trajectory_verdict(check)},
          {"per_configuration", configurations},
          {"per_segment", segments}};
}

}  // namespace sphereguard
