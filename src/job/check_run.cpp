#include "sphereguard/job/check_run.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "sphereguard/io/sphere_set_file.hpp"
#include "sphereguard/io/trajectory_check_json.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/path/path_tracker.hpp"

namespace sphereguard {

namespace {

// Configuration i as a waypoint result: its pose checks and distances (rad, m).
WaypointResult configuration_result(const PoseProblem& problem, const ConfigurationCheck& c,
                                    const std::optional<Eigen::VectorXd>& q, PoseWorkspace& ws) {
  WaypointResult w;
  w.q = q ? *q : Eigen::VectorXd::Zero(problem.model.num_joints());
  w.solved = c.present && c.joints_in_limits && c.collision_free;
  w.failure = !c.present ? "no pose" : c.failure;
  w.verification.joints_in_limits = c.joints_in_limits;
  w.verification.collision_free = c.collision_free;
  w.verification.min_clearance = c.min_clearance;
  w.verification.target_in_front = true;
  w.verification.ok = w.solved;
  w.verification.failure = w.failure;
  if (q) w.distances = waypoint_distances(problem, *q, ws);
  return w;
}

// The nozzle tip at q as a target: its position and the normal facing the nozzle (m, W).
Waypoint tip_waypoint(const RobotModel& model, const Eigen::VectorXd& q, KinematicsData& data) {
  forward_kinematics(model, q, data);
  const Eigen::Isometry3d& X_WT = data.X_WT;
  return {X_WT.translation(), -X_WT.linear().col(2), 0.0};
}

// The configurations as the run's waypoints: their checks, distances and nozzle tips.
void add_configurations(BridgeRun& run,
                        const std::vector<std::optional<Eigen::VectorXd>>& configurations,
                        const TrajectoryCheck& check) {
  const PoseProblem problem = bridge_pose_problem(run);
  PoseWorkspace ws = make_pose_workspace(problem);
  KinematicsData data = make_kinematics_data(run.scene.robot.model);
  for (std::size_t i = 0; i < configurations.size(); ++i) {
    const std::optional<Eigen::VectorXd>& q = configurations[i];
    WaypointResult w = configuration_result(problem, check.configurations[i], q, ws);
    Waypoint target = q ? tip_waypoint(run.scene.robot.model, *q, data) : Waypoint{};
    if (!run.path.empty()) {
      if (!q) target = run.path.back();  // a missing pose: drawn where the last one was
      target.arc_length =
          run.path.back().arc_length + (target.position - run.path.back().position).norm();
    }
    run.track.solved += w.solved ? 1 : 0;
    run.track.waypoints.push_back(std::move(w));
    run.path.push_back(target);
  }
}

// The check's segments as the run's: checked, certified, the largest joint step (rad).
void add_segments(BridgeRun& run, const std::vector<std::optional<Eigen::VectorXd>>& configurations,
                  const TrajectoryCheck& check) {
  for (std::size_t i = 0; i < check.segments.size(); ++i) {
    const SegmentVerdict& s = check.segments[i];
    SegmentResult segment;
    segment.checked = s.checked;
    segment.certified = s.checked && s.check.certified;
    segment.check = s.check;
    if (s.checked) {  // both ends are present
      segment.max_joint_step = (*configurations[i + 1] - *configurations[i]).cwiseAbs().maxCoeff();
      run.track.max_joint_step = std::max(run.track.max_joint_step, segment.max_joint_step);
    }
    run.track.segments_certified += segment.certified ? 1 : 0;
    run.track.segments.push_back(segment);
  }
}

}  // namespace

BridgeRun checked_trajectory_run(const Scene& scene, const RobotSpheres& spheres,
                                 SphereModel sphere_model, SpherizeResult environment,
                                 const std::vector<std::optional<Eigen::VectorXd>>& configurations,
                                 const TrajectoryCheck& check) {
  BridgeRun run;
  run.scene = scene;
  run.spheres = spheres;
  run.sphere_model = sphere_model;
  run.certificate = environment.certificate;
  run.scan_additions = std::move(environment.scan_additions);
  run.environment = SphereIndex(std::move(environment.spheres));
  run.limits = robot_dynamics_limits(scene.robot);
  add_configurations(run, configurations, check);
  add_segments(run, configurations, check);
  run.track.collision_free = check.safe;
  // The run's path is the nozzle tip's: no corners to mark on the plots.
  run.scene.task.path = SurfacePathSpec{};
  for (const Waypoint& w : run.path)
    run.scene.task.path.targets.push_back({w.position, w.normal, {}, {}});
  const nlohmann::json json = trajectory_check_json(check, spheres);
  run.checked = CheckedTrajectory{check.safe, json["verdict"].get<std::string>()};
  return run;
}

void add_checked_outputs(const BridgeRun& run, const nlohmann::json& check_json, OutputSet& set) {
  set.add("check.json", check_json.dump(2) + "\n");
  add_sphere_set(set, run.environment.spheres(), run.certificate);
  if (!run.scan_additions.empty()) {
    set.add("scan_additions.csv", scan_additions_csv(run.scan_additions));
  }
}

}  // namespace sphereguard
