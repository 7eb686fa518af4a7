#include "sphereguard/job/bridge_job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

#include "sphereguard/core/error.hpp"
#include "sphereguard/core/output_set.hpp"
#include "sphereguard/io/joint_trajectory_yaml.hpp"
#include "sphereguard/io/plan_json.hpp"
#include "sphereguard/io/robot_sources.hpp"
#include "sphereguard/io/scene_json.hpp"
#include "sphereguard/io/sphere_set_file.hpp"
#include "sphereguard/job/clearance_groups.hpp"
#include "sphereguard/job/plan_job.hpp"
#include "sphereguard/robot/sphere_models.hpp"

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

// The model's joint names in joint order (k-th column q<k>_deg of trajectory.csv).
nlohmann::json joint_names(const RobotModel& model) {
  nlohmann::json names = nlohmann::json::array();
  for (const Joint& j : model.joints) names.push_back(j.name);
  return names;
}

nlohmann::json path_json(const BridgeRun& run) {
  nlohmann::json waypoints = nlohmann::json::array();
  for (const Waypoint& w : run.path) {
    waypoints.push_back({{"position", vec(w.position)}, {"normal", vec(w.normal)}});
  }
  return {{"standoff", run.scene.task.options.standoff},
          {"cone_deg", run.scene.task.options.cone * kDeg},
          {"waypoints", waypoints}};
}

// Labels of the distance columns: d1..dk robot spheres, then the flange and nozzle-tip points.
std::size_t distance_columns(const BridgeRun& run) {
  return run.spheres.spheres.size() + 2;
}

std::string bridge_joint_trajectory_yaml(const BridgeRun& run) {
  std::vector<Eigen::VectorXd> q;
  std::vector<double> t_s;
  for (const MotionRow& row : run.motion) {
    if (!row.q) continue;
    q.push_back(*row.q);
    t_s.push_back(row.t_s);
  }
  std::vector<std::string> names;
  for (const Joint& j : run.scene.robot.model.joints) names.push_back(j.name);
  return joint_trajectory_yaml(names, q, t_s, "");
}

std::string trajectory_csv(const BridgeRun& run) {
  const int dof = run.scene.robot.model.num_joints();
  std::string out = "waypoint,t_s";
  for (int j = 1; j <= dof; ++j) out += ",q" + std::to_string(j) + "_deg";
  out += ",kind\n";
  char cell[64];
  for (const MotionRow& row : run.motion) {
    // Only cleaning waypoints have a number; a failed one has no pose and no time: its cells stay
    // empty (see summary.json for the reason).
    if (row.waypoint > 0) out += std::to_string(row.waypoint);
    if (row.q) {
      std::snprintf(cell, sizeof cell, ",%.6f", row.t_s);
      out += cell;
    } else {
      out += ",";
    }
    for (int j = 0; j < dof; ++j) {
      if (row.q) {
        std::snprintf(cell, sizeof cell, ",%.6f", (*row.q)[j] * kDeg);
        out += cell;
      } else {
        out += ",";
      }
    }
    out += std::string(",") + row.kind + "\n";
  }
  return out;
}

// The inner configurations of a solved plan (its ends are the rows around them) as planned rows.
void add_planned_rows(const BridgeRun& run, const PlannedMotion* motion,
                      std::vector<MotionRow>& rows) {
  if (motion == nullptr || !motion->plan.solved()) return;
  const std::vector<Eigen::VectorXd>& q = motion->plan.waypoints;
  const int index = static_cast<int>(motion - run.planned.data());
  for (std::size_t k = 1; k + 1 < q.size(); ++k) rows.push_back({q[k], "planned", 0, -1.0, index});
}

// The executed motion: home, the home motion's planned configurations, the waypoints with the
// planned configurations of every bridged segment, the motion back and home; then time stamps
// over the rows with a configuration (time_parameterize, rest to rest per straight motion).
std::vector<MotionRow> executed_motion(const BridgeRun& run) {
  std::vector<MotionRow> rows;
  const PlannedMotion* out = nullptr;
  const PlannedMotion* back = nullptr;
  for (const PlannedMotion& m : run.planned) {
    if (m.from_waypoint == 0) out = &m;
    if (m.to_waypoint == 0) back = &m;
  }
  const bool home = run.scene.robot.home.size() == run.scene.robot.model.num_joints();
  if (home) rows.push_back({run.scene.robot.home, "home", 0});
  add_planned_rows(run, out, rows);
  const std::vector<WaypointResult>& w = run.track.waypoints;
  for (std::size_t k = 0; k < w.size(); ++k) {
    rows.push_back({w[k].solved ? std::optional<Eigen::VectorXd>(w[k].q) : std::nullopt, "waypoint",
                    static_cast<int>(k + 1)});
    if (k + 1 < w.size()) add_planned_rows(run, bridge_for_segment(run, k), rows);
  }
  add_planned_rows(run, back, rows);
  if (home) rows.push_back({run.scene.robot.home, "home", 0});
  std::vector<Eigen::VectorXd> present;
  for (const MotionRow& row : rows) {
    if (row.q) present.push_back(*row.q);
  }
  if (present.empty()) return rows;
  const TimedPath timed = time_parameterize(present, run.limits);
  std::size_t k = 0;
  for (MotionRow& row : rows) {
    if (row.q) row.t_s = timed.t_s[k++];
  }
  return rows;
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

// "waypoints 12-31 failed" or "waypoint 66 failed": the failed waypoints among [first, last].
std::string failed_ends(const TrackResult& t, std::size_t first, std::size_t last) {
  std::size_t lo = last + 1, hi = 0;
  for (std::size_t w = first; w <= last && w < t.waypoints.size(); ++w) {
    if (t.waypoints[w].solved) continue;
    lo = std::min(lo, w);
    hi = w;
  }
  if (lo > hi) return "its ends were not solved";
  return (lo == hi ? "waypoint " + std::to_string(lo + 1)
                   : "waypoints " + std::to_string(lo + 1) + "-" + std::to_string(hi + 1)) +
         " failed";
}

// Consecutive failed waypoints with the same kind of failure, one entry each; the reason shown is
// the worst waypoint's (the smallest reach margin when out of reach, else the first).
nlohmann::json failure_groups(const TrackResult& t) {
  nlohmann::json out = nlohmann::json::array();
  const std::size_t n = t.waypoints.size();
  for (std::size_t w = 0; w < n;) {
    if (t.waypoints[w].solved) {
      ++w;
      continue;
    }
    const std::string& kind = t.waypoints[w].verification.failure_kind;
    std::size_t end = w, worst = w;
    while (end + 1 < n && !t.waypoints[end + 1].solved &&
           t.waypoints[end + 1].verification.failure_kind == kind) {
      ++end;
      if (t.waypoints[end].verification.reach_margin < t.waypoints[worst].verification.reach_margin)
        worst = end;
    }
    if (kind != "out of reach") worst = w;
    const std::string range =
        w == end ? "waypoint " + std::to_string(w + 1)
                 : "waypoints " + std::to_string(w + 1) + "-" + std::to_string(end + 1);
    out.push_back({{"from_waypoint", w + 1},
                   {"to_waypoint", end + 1},
                   {"count", end - w + 1},
                   {"kind", kind},
                   {"worst_waypoint", worst + 1},
                   {"message", range + ": " + t.waypoints[worst].failure}});
    w = end + 1;
  }
  return out;
}

// Runs of consecutive segments that were not checked, and the failed waypoints that explain them.
nlohmann::json unchecked_segment_groups(const TrackResult& t) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t s = 0; s < t.segments.size();) {
    if (t.segments[s].checked) {
      ++s;
      continue;
    }
    std::size_t end = s;
    while (end + 1 < t.segments.size() && !t.segments[end + 1].checked) ++end;
    const std::string span =
        s == end ? "segment " + std::to_string(s + 1) + " -> " + std::to_string(s + 2)
                 : "segments " + std::to_string(s + 1) + " -> " + std::to_string(s + 2) + " .. " +
                       std::to_string(end + 1) + " -> " + std::to_string(end + 2);
    out.push_back({{"from_waypoint", s + 1},
                   {"to_waypoint", end + 2},
                   {"message", "not checked: " + span + ": " + failed_ends(t, s, end + 1)}});
    s = end + 1;
  }
  return out;
}

std::vector<JointStepWarning> step_warnings(const BridgeRun& run) {
  std::vector<std::optional<Eigen::VectorXd>> q;
  for (const WaypointResult& w : run.track.waypoints) {
    q.push_back(w.solved ? std::optional<Eigen::VectorXd>(w.q) : std::nullopt);
  }
  return large_joint_steps(run.scene.robot.model, q, run.scene.task.max_joint_step, "waypoints");
}

}  // namespace

nlohmann::json robot_scene_json(const RobotModel& model, const RobotSpheres& spheres) {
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
          {"joint_names", joint_names(model)},
          {"base", pose_json(model.X_WB)},
          {"joints", joints},
          {"tool", {{"position", vec(model.tool.position_F)}, {"axis", vec(model.tool.axis_F)}}},
          {"spheres", list}};
}

SpherizeResult certified_environment(const Scene& scene, const RobotSpheres& spheres,
                                     const std::function<void(const std::string&)>& progress) {
  // The smallest robot sphere sets the environment spacing (docs/safety.md section 1).
  EnvSpheresConfig env = scene.env;
  env.robot_radius = spacing_robot_radius(scene.env, spheres).radius;
  SpherizeOptions options = spherize_options(env);
  options.progress = progress;
  SpherizeResult spherized = spherize(scene.structure, options);
  if (!spherized.certificate.safe) {
    throw InputError(scene.source + ": environment spheres are not certified safe: " +
                     unsafe_reason(spherized.certificate));
  }
  return spherized;
}

void spherize_run_environment(BridgeRun& run,
                              const std::function<void(const std::string&)>& progress) {
  run.scene.env.robot_radius = spacing_robot_radius(run.scene.env, run.spheres).radius;
  const auto start = std::chrono::steady_clock::now();
  SpherizeResult spherized = certified_environment(run.scene, run.spheres, progress);
  run.certificate = spherized.certificate;
  run.scan_additions = std::move(spherized.scan_additions);
  run.environment = SphereIndex(std::move(spherized.spheres));
  run.spherize_ms = elapsed_ms(start);
}

BridgeRun run_bridge_job(const Scene& scene, const BridgeJobOptions& options) {
  if (!scene.has_task) {
    throw InputError(scene.source + ": the scene has no 'task' section (a path to clean)");
  }
  const double reach = tip_reach_bound(scene.robot.model);
  if (scene.task.options.standoff > reach) {
    char text[300];
    std::snprintf(text, sizeof text,
                  "%s: task.standoff %g m is larger than the arm's reach %.3f m: no target can be "
                  "reached (did you mean %.3f m?)",
                  scene.source.c_str(), scene.task.options.standoff, reach,
                  scene.task.options.standoff / 1000.0);
    throw InputError(text);
  }
  BridgeRun run;
  run.scene = scene;
  run.path = make_surface_path(scene.task.path);
  require_path_on_structure(scene.task.path, run.path, scene.structure, scene.task.max_path_offset,
                            scene.source);
  run.spheres = robot_spheres_for(scene.robot, options.robot_spheres);
  run.sphere_model = options.robot_spheres.value_or(scene.robot.sphere_model);
  spherize_run_environment(run, options.spherize_progress);

  const PoseProblem problem = bridge_pose_problem(run);
  TrackOptions track = options.track;
  track.task = scene.task.options;
  Eigen::VectorXd q_start = scene.robot.start.size() == scene.robot.model.num_joints()
                                ? scene.robot.start
                                : Eigen::VectorXd::Zero(scene.robot.model.num_joints());
  const auto start = std::chrono::steady_clock::now();
  run.track = track_path(problem, run.path, q_start, track);
  run.solve_ms = elapsed_ms(start);

  plan_bridge_motions(run, options);
  return run;
}

PoseProblem bridge_pose_problem(const BridgeRun& run) {
  PoseProblem problem{run.scene.robot.model,     run.spheres,
                      run.environment,           run.scene.task.weights,
                      run.scene.task.tolerances, 1.0};
  problem.certified_robot_radius = run.certificate.robot_radius;
  problem.structure = &run.scene.structure;  // names the part a colliding sphere touches
  return problem;
}

namespace {

// The motion of `reuse` from -> to between exactly a and b that is solved, or nullptr.
const PlannedMotion* reusable(const std::vector<PlannedMotion>& reuse, int from, int to,
                              const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  for (const PlannedMotion& m : reuse) {
    if (m.from_waypoint != from || m.to_waypoint != to || !m.plan.solved()) continue;
    const std::vector<Eigen::VectorXd>& q = m.plan.waypoints;
    if (q.size() >= 2 && q.front() == a && q.back() == b) return &m;
  }
  return nullptr;
}

}  // namespace

std::vector<int> plan_bridge_motions(BridgeRun& run, const BridgeJobOptions& options,
                                     const std::vector<PlannedMotion>& reuse) {
  const auto start = std::chrono::steady_clock::now();
  const Scene& scene = run.scene;
  const PoseProblem problem = bridge_pose_problem(run);
  run.planned.clear();
  run.limits = robot_dynamics_limits(scene.robot);
  std::vector<int> kept;
  if (options.plan_motions) {
    PlanOptions plan = options.plan;
    plan.segment = options.track.segments;
    std::optional<MotionPlanner> planner;  // prepared at the first motion, for all of them
    auto add = [&](int from, int to, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                   std::string why) {
      if (const PlannedMotion* old = reusable(reuse, from, to, a, b)) {
        PlannedMotion again = *old;
        again.straight_failure = std::move(why);
        if (recertify_plan(problem, again.plan, plan)) {
          kept.push_back(static_cast<int>(run.planned.size()));
          run.planned.push_back(std::move(again));
          return;
        }
      }
      if (!planner) planner.emplace(problem);
      run.planned.push_back({from, to, std::move(why), planner->plan(a, b, plan)});
    };
    const std::vector<WaypointResult>& w = run.track.waypoints;
    const bool home = scene.robot.home.size() == scene.robot.model.num_joints();
    if (home && !w.empty() && w.front().solved) add(0, 1, scene.robot.home, w.front().q, "");
    for (std::size_t k = 0; k < run.track.segments.size(); ++k) {
      const SegmentResult& segment = run.track.segments[k];
      if (!segment.checked || segment.certified) continue;
      add(static_cast<int>(k + 1), static_cast<int>(k + 2), w[k].q, w[k + 1].q,
          segment.check.certified ? "an intermediate point of the 10-deg rule collides"
                                  : segment.check.failure);
    }
    if (home && !w.empty() && w.back().solved) {
      add(static_cast<int>(w.size()), 0, w.back().q, scene.robot.home, "");
    }
  }
  run.plan_ms = elapsed_ms(start);
  run.motion = executed_motion(run);
  return kept;
}

const PlannedMotion* bridge_for_segment(const BridgeRun& run, std::size_t w) {
  for (const PlannedMotion& m : run.planned) {
    if (m.from_waypoint == static_cast<int>(w + 1) && m.to_waypoint == static_cast<int>(w + 2))
      return &m;
  }
  return nullptr;
}

namespace {

// Segments whose straight motion is not certified and that no solved plan bridges.
int unbridged_segments(const BridgeRun& run) {
  int count = 0;
  for (std::size_t s = 0; s < run.track.segments.size(); ++s) {
    if (run.track.segments[s].certified) continue;
    const PlannedMotion* m = bridge_for_segment(run, s);
    if (m == nullptr || !m->plan.solved()) ++count;
  }
  return count;
}

// Home motions the scene asks for (two with a home) that are not solved plans.
int failed_home_motions(const BridgeRun& run) {
  if (run.scene.robot.home.size() != run.scene.robot.model.num_joints()) return 0;
  int solved = 0;
  for (const PlannedMotion& m : run.planned) {
    if ((m.from_waypoint == 0 || m.to_waypoint == 0) && m.plan.solved()) ++solved;
  }
  return 2 - solved;
}

nlohmann::json planned_motions_json(const BridgeRun& run) {
  nlohmann::json out = nlohmann::json::array();
  for (const PlannedMotion& m : run.planned) {
    const double clearance = plan_min_clearance(m.plan);
    // The motion's own duration: from its first configuration's time stamp to its last's.
    double duration = 0.0;
    if (m.plan.solved()) duration = time_parameterize(m.plan.waypoints, run.limits).duration_s();
    out.push_back({{"from_waypoint", m.from_waypoint == 0 ? nlohmann::json(nullptr)
                                                          : nlohmann::json(m.from_waypoint)},
                   {"to_waypoint",
                    m.to_waypoint == 0 ? nlohmann::json(nullptr) : nlohmann::json(m.to_waypoint)},
                   {"from", planned_end_label(m.from_waypoint)},
                   {"to", planned_end_label(m.to_waypoint)},
                   {"status", to_string(m.plan.status)},
                   {"waypoints", m.plan.waypoints.size()},
                   {"segments_certified", m.plan.segments.size()},
                   {"min_clearance_m",
                    std::isfinite(clearance) ? nlohmann::json(clearance) : nlohmann::json(nullptr)},
                   {"length_rad", m.plan.length},
                   {"plan_time_ms", m.plan.total_ms},
                   {"duration_s", duration},
                   {"straight_failure", m.straight_failure},
                   {"message", m.plan.message}});
  }
  return out;
}

}  // namespace

std::string planned_end_label(int waypoint) {
  return waypoint == 0 ? "home" : "waypoint " + std::to_string(waypoint);
}

bool bridge_safe(const BridgeRun& run) {
  if (run.checked) return run.checked->safe;
  if (!uncertified_robot_sphere(run.spheres, run.certificate.robot_radius).empty()) return false;
  return run.track.solved == static_cast<int>(run.track.waypoints.size()) &&
         unbridged_segments(run) == 0 && failed_home_motions(run) == 0;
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
  nlohmann::json by_link = nlohmann::json::array();  // every link with spheres, the base too
  for (const SphereLink& link : sphere_links(run)) {
    std::size_t closest = 0;
    const double d =
        group_min_clearance(run, {link.name, link.name, link.link, link.spheres}, &closest);
    const bool found = std::isfinite(d);
    by_link.push_back(
        {{"link", link.link},
         {"name", link.name},
         {"spheres", link.spheres.size()},
         {"moves", link.moves},
         {"min_clearance_m", found ? nlohmann::json(d) : nlohmann::json(nullptr)},
         {"closest", found ? nlohmann::json("d" + std::to_string(closest + 1)) : nlohmann::json()},
         {"closest_sphere",
          found ? nlohmann::json(distance_column_name(run, closest)) : nlohmann::json()}});
  }
  nlohmann::json failures = nlohmann::json::array();
  for (std::size_t w = 0; w < t.waypoints.size(); ++w) {
    if (!t.waypoints[w].solved) {
      failures.push_back({{"waypoint", w + 1}, {"reason", t.waypoints[w].failure}});
    }
  }
  nlohmann::json uncertified = nlohmann::json::array();
  for (std::size_t s = 0; s < t.segments.size(); ++s) {
    const SegmentResult& segment = t.segments[s];
    if (segment.certified) continue;
    const PlannedMotion* bridge = bridge_for_segment(run, s);
    if (bridge != nullptr && bridge->plan.solved()) continue;  // in planned_motions
    std::string reason;
    if (!segment.checked) {
      reason = "not checked: " + failed_ends(t, s, s + 1);
    } else if (!segment.check.certified) {
      reason = segment.check.failure;
    } else {
      reason = "an intermediate point of the 10-deg rule collides";
    }
    if (bridge != nullptr) reason += "; no planned motion either: " + bridge->plan.message;
    uncertified.push_back({{"from_waypoint", s + 1},
                           {"to_waypoint", s + 2},
                           {"checked", segment.checked},
                           {"reason", reason}});
  }
  nlohmann::json steps = nlohmann::json::array();
  for (const JointStepWarning& w : step_warnings(run)) {
    steps.push_back({{"from_waypoint", w.from + 1},
                     {"to_waypoint", w.from + 2},
                     {"joint", w.joint + 1},
                     {"step_deg", w.step * kDeg},
                     {"message", w.message}});
  }
  nlohmann::json additions = nlohmann::json::array();  // scan points off the CAD, per cloud
  for (const ScanAdditions& a : run.scan_additions) {
    additions.push_back({{"cloud", a.cloud}, {"points", a.points_C.size()}});
  }
  int intermediate = 0;
  for (const SegmentResult& s : t.segments) intermediate += s.intermediate_points;
  return {{"joints", run.scene.robot.model.num_joints()},
          {"joint_names", joint_names(run.scene.robot.model)},
          {"waypoints", t.waypoints.size()},
          {"solved", t.solved},
          {"collision_free", t.collision_free},
          {"segments", t.segments.size()},
          {"segments_certified", t.segments_certified},
          {"intermediate_points", intermediate},
          {"min_clearance_m", clearance},
          {"sphere_model", to_string(run.sphere_model)},
          {"min_clearance_by_link", by_link},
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
          {"failure_groups", failure_groups(t)},
          {"uncertified_segments", uncertified},
          {"unchecked_segment_groups", unchecked_segment_groups(t)},
          {"max_joint_step_bound_deg", run.scene.task.max_joint_step * kDeg},
          {"joint_step_warnings", steps},
          {"scan_additions", additions},
          {"scan_regions", scan_regions_json(scan_regions(run.scan_additions))},
          {"planned_segments", run.planned.size()},
          {"planned_motions", planned_motions_json(run)},
          {"plan_time_ms", run.plan_ms},
          {"duration_s", run.motion.empty() ? 0.0 : run.motion.back().t_s},
          {"motions_certified", bridge_safe(run)},
          {"verdict", bridge_verdict(run)}};
}

nlohmann::json scan_regions_json(const std::vector<ScanRegion>& regions) {
  nlohmann::json out = nlohmann::json::array();
  for (const ScanRegion& r : regions) {
    out.push_back({{"cloud", r.cloud},
                   {"points", r.points},
                   {"max_deviation_m", r.max_deviation},
                   {"farthest", vec(r.farthest_W)},
                   {"min", vec(r.lo_W)},
                   {"max", vec(r.hi_W)},
                   {"size_m", vec(r.hi_W - r.lo_W)}});
  }
  return out;
}

std::string bridge_verdict(const BridgeRun& run) {
  if (run.checked) return run.checked->verdict;
  const TrackResult& t = run.track;
  const int n = static_cast<int>(t.waypoints.size());
  // A certificate for larger robot spheres proves nothing for these: never SAFE.
  const std::string uncertified =
      uncertified_robot_sphere(run.spheres, run.certificate.robot_radius);
  if (!uncertified.empty()) return uncertified + " (nothing is certified)";
  int bridged = 0, home = 0;
  for (const PlannedMotion& m : run.planned) {
    if (!m.plan.solved()) continue;
    (m.from_waypoint == 0 || m.to_waypoint == 0 ? home : bridged) += 1;
  }
  if (bridge_safe(run)) {
    std::string why = "SAFE: all " + std::to_string(n) + " waypoints solved and verified, all " +
                      std::to_string(t.segments.size()) + " segments certified collision-free";
    if (bridged > 0) {
      why += " (" + std::to_string(bridged) + " by a planned motion)";
    }
    if (home > 0) why += ", both home motions planned and certified";
    return why;
  }
  std::string why = "UNSAFE:";
  if (t.solved < n) why += " " + std::to_string(n - t.solved) + " waypoint(s) failed;";
  const int bad = unbridged_segments(run);
  if (bad > 0) why += " " + std::to_string(bad) + " segment(s) not certified;";
  const int home_failed = failed_home_motions(run);
  if (home_failed > 0) why += " " + std::to_string(home_failed) + " home motion(s) not planned;";
  why.pop_back();
  return why;
}

void add_bridge_outputs(const BridgeRun& run, OutputSet& set) {
  set.add("trajectory.csv", trajectory_csv(run));
  // For replay elsewhere only a motion that is certified whole: an unsafe run has none.
  if (bridge_safe(run)) set.add("joint_trajectory.yaml", bridge_joint_trajectory_yaml(run));
  set.add("distances.csv", distances_csv(run));
  set.add("summary.json", bridge_summary(run).dump(2) + "\n");
  add_sphere_set(set, run.environment.spheres(), run.certificate);
  nlohmann::json scene =
      scene_to_json(run.scene.structure, run.environment.spheres(), run.certificate);
  scene["robot"] = robot_scene_json(run.scene.robot.model, run.spheres);
  scene["path"] = path_json(run);
  set.add("scene.json", scene.dump(2) + "\n");
  if (!run.scan_additions.empty()) {
    set.add("scan_additions.csv", scan_additions_csv(run.scan_additions));
  }
}

void write_bridge_outputs(const BridgeRun& run, const std::filesystem::path& dir) {
  OutputSet set(dir);
  add_bridge_outputs(run, set);
  set.commit();
}

}  // namespace sphereguard
