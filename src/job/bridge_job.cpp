#include "sphereguard/job/bridge_job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/atomic_file.hpp"
#include "sphereguard/io/robot_sources.hpp"
#include "sphereguard/io/scene_json.hpp"

namespace sphereguard {

namespace {

constexpr double kDeg = 180.0 / M_PI;

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

nlohmann::json vec(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

// {"position": [x, y, z], "rotation": rows of R} of a rigid transform.
nlohmann::json pose_json(const Eigen::Isometry3d& X) {
  nlohmann::json rotation = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) {
    rotation.push_back({X.linear()(i, 0), X.linear()(i, 1), X.linear()(i, 2)});
  }
  return {{"position", vec(X.translation())}, {"rotation", rotation}};
}

nlohmann::json robot_json(const RobotModel& model, const RobotSpheres& spheres) {
  nlohmann::json joints = nlohmann::json::array();
  for (const Joint& j : model.joints) {
    joints.push_back({{"name", j.name},
                      {"X_PJ", pose_json(j.X_PJ)},
                      {"X_JL", pose_json(j.X_JL)},
                      {"offset", j.offset},
                      {"min_deg", j.min * kDeg},
                      {"max_deg", j.max * kDeg}});
  }
  nlohmann::json list = nlohmann::json::array();
  for (const RobotSphere& s : spheres.spheres) {
    list.push_back(
        {{"name", s.name}, {"link", s.link}, {"center", vec(s.center_L)}, {"radius", s.radius}});
  }
  return {{"name", model.name},
          {"base", pose_json(model.X_WB)},
          {"joints", joints},
          {"tool", {{"position", vec(model.tool.position_F)}, {"axis", vec(model.tool.axis_F)}}},
          {"spheres", list}};
}

nlohmann::json path_json(const BridgeRun& run) {
  nlohmann::json waypoints = nlohmann::json::array();
  for (const Waypoint& w : run.path) {
    waypoints.push_back({{"position", vec(w.position)}, {"normal", vec(w.normal)}});
  }
  return {{"standoff", run.scene.task.standoff},
          {"cone_deg", run.scene.task.cone * kDeg},
          {"waypoints", waypoints}};
}

// Labels of the distance columns: d1..dk robot spheres, then the flange and nozzle-tip points.
std::size_t distance_columns(const BridgeRun& run) {
  return run.spheres.spheres.size() + 2;
}

std::string trajectory_csv(const BridgeRun& run) {
  std::string out = "waypoint,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg\n";
  char cell[64];
  for (std::size_t w = 0; w < run.track.waypoints.size(); ++w) {
    const WaypointResult& r = run.track.waypoints[w];
    out += std::to_string(w + 1);
    for (int j = 0; j < 6; ++j) {
      // A failed waypoint has no pose: its cells stay empty (see summary.json for the reason).
      if (r.solved) {
        std::snprintf(cell, sizeof cell, ",%.6f", r.q[j] * kDeg);
        out += cell;
      } else {
        out += ",";
      }
    }
    out += "\n";
  }
  return out;
}

std::string distances_csv(const BridgeRun& run) {
  std::string out = "waypoint";
  for (std::size_t k = 1; k <= distance_columns(run); ++k) out += ",d" + std::to_string(k);
  out += "\n";
  char cell[64];
  for (std::size_t w = 0; w < run.track.waypoints.size(); ++w) {
    const WaypointResult& r = run.track.waypoints[w];
    out += std::to_string(w + 1);
    for (std::size_t k = 0; k < distance_columns(run); ++k) {
      if (r.solved && k < r.distances.size()) {
        std::snprintf(cell, sizeof cell, ",%.6f", r.distances[k]);
        out += cell;
      } else {
        out += ",";
      }
    }
    out += "\n";
  }
  return out;
}

}  // namespace

SpherizeResult certified_environment(const Scene& scene, const RobotSpheres& spheres) {
  // The smallest robot sphere sets the environment spacing (DESIGN.md section 2).
  EnvSpheresConfig env = scene.env;
  env.robot_radius = spheres.min_radius();
  SpherizeResult spherized = spherize(scene.structure, spherize_options(env));
  if (!spherized.certificate.safe) {
    throw InputError("environment spheres are not certified safe (guaranteed clearance " +
                     std::to_string(spherized.certificate.guaranteed_clearance) + " m < Ds)");
  }
  return spherized;
}

BridgeRun run_bridge_job(const Scene& scene, const BridgeJobOptions& options) {
  if (!scene.has_task) {
    throw InputError(scene.source + ": the scene has no 'task' section (a path to clean)");
  }
  BridgeRun run;
  run.scene = scene;
  run.spheres = robot_spheres_for(scene.robot, options.robot_spheres);
  run.scene.env.robot_radius = run.spheres.min_radius();
  auto start = std::chrono::steady_clock::now();
  SpherizeResult spherized = certified_environment(scene, run.spheres);
  run.certificate = spherized.certificate;
  run.scan_additions = std::move(spherized.scan_additions);
  run.environment = SphereIndex(std::move(spherized.spheres));
  run.spherize_ms = elapsed_ms(start);
  run.path = make_surface_path(scene.task.path);

  PoseProblem problem{scene.robot.model,  run.spheres,           run.environment,
                      scene.task.weights, scene.task.tolerances, 1.0};
  TrackOptions track = options.track;
  track.standoff = scene.task.standoff;
  track.cone = scene.task.cone;
  Eigen::VectorXd q_start = scene.robot.start.size() == scene.robot.model.num_joints()
                                ? scene.robot.start
                                : Eigen::VectorXd::Zero(scene.robot.model.num_joints());
  start = std::chrono::steady_clock::now();
  run.track = track_path(problem, run.path, q_start, track);
  run.solve_ms = elapsed_ms(start);
  return run;
}

nlohmann::json bridge_summary(const BridgeRun& run) {
  const TrackResult& t = run.track;
  const std::size_t columns = distance_columns(run);
  std::vector<double> minimum(columns, std::numeric_limits<double>::infinity());
  double aim = 0.0, standoff = 0.0, cone = 0.0;
  bool limits = true;
  for (const WaypointResult& w : t.waypoints) {
    if (!w.solved) continue;
    for (std::size_t k = 0; k < columns && k < w.distances.size(); ++k) {
      minimum[k] = std::min(minimum[k], w.distances[k]);
    }
    aim = std::max(aim, w.verification.aim_error);
    standoff = std::max(standoff, w.verification.standoff_error);
    cone = std::max(cone, w.verification.cone_angle);
    limits = limits && w.verification.joints_in_limits;
  }
  nlohmann::json clearance;
  for (std::size_t k = 0; k < columns; ++k) {
    clearance["d" + std::to_string(k + 1)] =
        std::isfinite(minimum[k]) ? nlohmann::json(minimum[k]) : nlohmann::json(nullptr);
  }
  nlohmann::json failures = nlohmann::json::array();
  for (std::size_t w = 0; w < t.waypoints.size(); ++w) {
    if (!t.waypoints[w].solved) {
      failures.push_back({{"waypoint", w + 1}, {"reason", t.waypoints[w].failure}});
    }
  }
  nlohmann::json uncertified = nlohmann::json::array();
  for (std::size_t s = 0; s < t.segments.size(); ++s) {
    if (!t.segments[s].certified) {
      uncertified.push_back(
          {{"from_waypoint", s + 1}, {"to_waypoint", s + 2}, {"checked", t.segments[s].checked}});
    }
  }
  nlohmann::json additions = nlohmann::json::array();  // scan points off the CAD, per cloud
  for (const ScanAdditions& a : run.scan_additions) {
    additions.push_back({{"cloud", a.cloud}, {"points", a.points_C.size()}});
  }
  int intermediate = 0;
  for (const SegmentResult& s : t.segments) intermediate += s.intermediate_points;
  return {{"waypoints", t.waypoints.size()},
          {"solved", t.solved},
          {"collision_free", t.collision_free},
          {"segments", t.segments.size()},
          {"segments_certified", t.segments_certified},
          {"intermediate_points", intermediate},
          {"min_clearance_m", clearance},
          {"max_joint_step_deg", t.max_joint_step * kDeg},
          {"max_aim_error_m", aim},
          {"max_standoff_error_m", standoff},
          {"max_cone_angle_deg", cone * kDeg},
          {"joint_limits_respected", limits},  // over the solved (reported) poses
          {"solve_time_ms", run.solve_ms},
          {"tracked_backward", t.backward},
          {"robot_spheres", run.spheres.spheres.size()},
          {"env_spheres", run.environment.spheres().size()},
          {"guaranteed_clearance_m", run.certificate.guaranteed_clearance},
          {"failed_waypoints", failures},
          {"uncertified_segments", uncertified},
          {"scan_additions", additions},
          {"verdict", bridge_verdict(run)}};
}

std::string bridge_verdict(const BridgeRun& run) {
  const TrackResult& t = run.track;
  const int n = static_cast<int>(t.waypoints.size());
  if (t.collision_free) {
    return "SAFE: all " + std::to_string(n) + " waypoints solved and verified, all " +
           std::to_string(t.segments.size()) + " segments certified collision-free";
  }
  std::string why = "UNSAFE:";
  if (t.solved < n) why += " " + std::to_string(n - t.solved) + " waypoint(s) failed;";
  const int bad = static_cast<int>(t.segments.size()) - t.segments_certified;
  if (bad > 0) why += " " + std::to_string(bad) + " segment(s) not certified;";
  why.pop_back();
  return why;
}

void write_bridge_outputs(const BridgeRun& run, const std::filesystem::path& dir) {
  write_file_atomic(dir / "trajectory.csv", trajectory_csv(run));
  write_file_atomic(dir / "distances.csv", distances_csv(run));
  write_file_atomic(dir / "summary.json", bridge_summary(run).dump(2) + "\n");
  write_file_atomic(dir / "env_spheres.csv", spheres_to_csv(run.environment.spheres()));
  write_file_atomic(dir / "certificate.json", certificate_to_json(run.certificate).dump(2) + "\n");
  nlohmann::json scene =
      scene_to_json(run.scene.structure, run.environment.spheres(), run.certificate);
  scene["robot"] = robot_json(run.scene.robot.model, run.spheres);
  scene["path"] = path_json(run);
  write_file_atomic(dir / "scene.json", scene.dump(2) + "\n");
  if (!run.scan_additions.empty()) {
    write_file_atomic(dir / "scan_additions.csv", scan_additions_csv(run.scan_additions));
  }
}

}  // namespace sphereguard
