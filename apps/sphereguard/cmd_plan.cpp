// `sphereguard plan`: a collision-free joint motion between two configurations, every segment
// certified, with time stamps (docs/planning.md).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "common/run_main.hpp"
#include "out_path.hpp"
#include "scene_options.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/core/output_set.hpp"
#include "sphereguard/io/joint_trajectory_yaml.hpp"
#include "sphereguard/io/plan_json.hpp"
#include "sphereguard/io/scene_json.hpp"
#include "sphereguard/io/sphere_set_file.hpp"
#include "sphereguard/job/plan_job.hpp"
#include "sphereguard/plan/motion_planner.hpp"
#include "sphereguard/plan/time_parameterization.hpp"
#include "sphereguard/report/html_report.hpp"

namespace sphereguard::cli {

namespace {

constexpr double kDeg = 180.0 / M_PI;

struct PlanArgs {
  SceneOptions scene;
  RobotSpheresOption robot_spheres;
  std::string from, to, to_target;
  bool degrees = false;
  std::uint64_t seed = 1;
  double time_limit_ms = 1000.0;
  std::string out = "sphereguard-plan";
};

// `text` as comma-separated finite numbers; InputError naming the option, the value and what was
// expected.
std::vector<double> parse_numbers(const std::string& text, const std::string& option,
                                  const std::string& expected) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    std::string cell = text.substr(start, comma == std::string::npos ? comma : comma - start);
    const std::size_t a = cell.find_first_not_of(" \t"), b = cell.find_last_not_of(" \t");
    cell = a == std::string::npos ? "" : cell.substr(a, b - a + 1);
    char* end = nullptr;
    const double value = std::strtod(cell.c_str(), &end);
    if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(value)) {
      throw InputError(option + ": value " + std::to_string(values.size() + 1) + " '" + cell +
                       "' is not a finite number (" + expected + ")");
    }
    values.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return values;
}

// `text`: "home" (the scene's robot.home_deg) or N comma-separated numbers (rad, deg with --deg).
// InputError naming the option and what was expected.
Eigen::VectorXd parse_configuration(const std::string& text, const std::string& option,
                                    const Scene& scene, bool degrees) {
  const int n = scene.robot.model.num_joints();
  const std::string expected = "expected " + std::to_string(n) + " comma-separated joint values (" +
                               (degrees ? "deg" : "rad, or deg with --deg") + ") or 'home'";
  if (text == "home") {
    if (scene.robot.home.size() != n) {
      throw InputError(option + " home: the scene " + scene.source + " has no robot.home_deg");
    }
    return scene.robot.home;
  }
  const std::vector<double> values = parse_numbers(text, option, expected);
  if (static_cast<int>(values.size()) != n) {
    throw InputError(option + ": " + expected + ", got " + std::to_string(values.size()) +
                     " value(s)");
  }
  Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(values.data(), n);
  return degrees ? Eigen::VectorXd(q / kDeg) : q;
}

// `text`: "x,y,z,nx,ny,nz": a point (m, W) and its outward normal (any length > 0).
PathTarget parse_target(const std::string& text) {
  const std::string expected =
      "expected x,y,z,nx,ny,nz: a point in metres and its outward surface normal, world frame";
  const std::vector<double> v = parse_numbers(text, "--to-target", expected);
  if (v.size() != 6) {
    throw InputError("--to-target: " + expected + ", got " + std::to_string(v.size()) +
                     " value(s)");
  }
  return make_path_target(Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]), "--to-target");
}

// plan.csv: t_s, q1_deg..qN_deg, kind ("start", "planned", "goal").
std::string plan_csv(const MotionPlan& plan, const TimedPath& timed, int dof) {
  std::string out = "t_s";
  for (int j = 1; j <= dof; ++j) out += ",q" + std::to_string(j) + "_deg";
  out += ",kind\n";
  char cell[64];
  for (std::size_t k = 0; k < plan.waypoints.size(); ++k) {
    std::snprintf(cell, sizeof cell, "%.6f", timed.t_s[k]);
    out += cell;
    for (int j = 0; j < dof; ++j) {
      std::snprintf(cell, sizeof cell, ",%.6f", plan.waypoints[k][j] * kDeg);
      out += cell;
    }
    out += k == 0 ? ",start\n" : k + 1 == plan.waypoints.size() ? ",goal\n" : ",planned\n";
  }
  return out;
}

nlohmann::json degrees_json(const Eigen::VectorXd& q) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index j = 0; j < q.size(); ++j) out.push_back(q[j] * kDeg);
  return out;
}

// plan.json's goal_target: the target, the task it was solved for and how its pose came out.
nlohmann::json goal_target_json(const PlanRun& run) {
  const PathTarget& t = *run.goal_target;
  const WaypointResult& pose = run.goal_pose;
  const PoseVerification& v = pose.verification;
  return {{"position", {t.position.x(), t.position.y(), t.position.z()}},
          {"normal", {t.normal.x(), t.normal.y(), t.normal.z()}},
          {"standoff_m", run.scene.task.options.standoff},
          {"cone_deg", run.scene.task.options.cone * kDeg},
          {"solved", pose.solved},
          {"failure", pose.failure},
          {"attempts", pose.attempts},
          {"aim_error_m", v.aim_error},
          {"standoff_error_m", v.standoff_error},
          {"cone_angle_deg", v.cone_angle * kDeg},
          {"min_clearance_m", v.min_clearance}};
}

int run_plan(const PlanArgs& args) {
  check_out_dir(args.out);
  const Scene scene = args.scene.resolve();
  for (const std::string& note : scene.robot.notes)
    std::fprintf(stderr, "note: %s\n", note.c_str());
  const Eigen::VectorXd q_start = parse_configuration(args.from, "--from", scene, args.degrees);
  if (args.to.empty() == args.to_target.empty()) {
    throw InputError(
        "plan: give the goal as either --to (a configuration) or --to-target (a "
        "point to aim the nozzle at), not both and not neither");
  }
  const std::optional<PathTarget> target =
      args.to_target.empty() ? std::nullopt : std::optional(parse_target(args.to_target));
  const Eigen::VectorXd q_goal =
      target ? Eigen::VectorXd() : parse_configuration(args.to, "--to", scene, args.degrees);
  if (!(args.time_limit_ms > 0.0) || !std::isfinite(args.time_limit_ms)) {
    throw InputError("--time-limit-ms: expected a number > 0, got " +
                     std::to_string(args.time_limit_ms));
  }
  PlanJobOptions options;
  options.robot_spheres = args.robot_spheres.resolve();
  options.plan.seed = args.seed;
  options.plan.time_limit_ms = args.time_limit_ms;
  const PlanRun run = target ? run_plan_to_target_job(scene, q_start, *target, options)
                             : run_plan_job(scene, q_start, q_goal, options);
  const MotionPlan& plan = run.plan;
  const JointDynamicsLimits& limits = run.limits;
  const SafetyCertificate& certificate = run.certificate;
  const int dof = scene.robot.model.num_joints();

  nlohmann::json document = motion_plan_json(plan);
  document["from_deg"] = degrees_json(q_start);
  document["to_deg"] = degrees_json(run.q_goal);
  document["goal_target"] = nullptr;
  if (run.goal_target) document["goal_target"] = goal_target_json(run);
  document["seed"] = args.seed;
  document["time_limit_ms"] = args.time_limit_ms;
  document["velocity_limits_deg_s"] = degrees_json(limits.velocity);
  document["acceleration_limits_deg_s2"] = degrees_json(limits.acceleration);
  document["duration_s"] = nullptr;
  std::printf("sphereguard plan: %s\n", scene.source.c_str());
  std::printf("  %-22s %zu spheres, guaranteed clearance %.2f mm >= Ds %.2f mm\n", "environment",
              run.environment.spheres().size(), 1e3 * certificate.guaranteed_clearance,
              1e3 * certificate.safety);
  if (run.goal_target) {
    const PoseVerification& v = run.goal_pose.verification;
    if (run.goal_pose.solved) {
      std::printf("  %-22s aim %.2f mm, stand-off error %.2f mm, cone %.1f deg (%d %s)\n",
                  "goal pose", 1e3 * v.aim_error, 1e3 * v.standoff_error, v.cone_angle * kDeg,
                  run.goal_pose.attempts, run.goal_pose.attempts == 1 ? "solve" : "solves");
    } else {
      std::printf("  %-22s not solved (%d solves)\n", "goal pose", run.goal_pose.attempts);
    }
  }
  std::printf("  %-22s %s\n", "status", to_string(plan.status));
  OutputSet set(args.out);  // plan.csv, plan.json, scene.json, report.html as one set
  std::string csv = "t_s";
  for (int j = 1; j <= dof; ++j) csv += ",q" + std::to_string(j) + "_deg";
  csv += ",kind\n";
  if (plan.solved()) {
    const TimedPath& timed = run.timed;
    csv = plan_csv(plan, timed, dof);
    std::vector<std::string> names;
    for (const Joint& j : scene.robot.model.joints) names.push_back(j.name);
    set.add("joint_trajectory.yaml", joint_trajectory_yaml(names, plan.waypoints, timed.t_s, ""));
    document["duration_s"] = timed.duration_s();
    document["t_s"] = timed.t_s;
    const double clearance = plan_min_clearance(plan);
    std::printf("  %-22s %zu waypoints, %zu segments certified, length %.3f rad\n", "motion",
                plan.waypoints.size(), plan.segments.size(), plan.length);
    std::printf("  %-22s %.4f m (sampled at the checked configurations)\n", "min clearance",
                clearance);
    std::printf("  %-22s %.3f s (rest to rest per segment)\n", "duration", timed.duration_s());
  }
  std::printf("  %-22s %.2f ms (search %.2f ms, shortcut %.2f ms, %d iterations)\n", "plan time",
              plan.total_ms, plan.plan_ms, plan.shortcut_ms, plan.iterations);
  std::printf("  %-22s %s\n", plan.solved() ? "summary" : "FAILED", plan.message.c_str());
  set.add("plan.csv", csv);
  set.add("plan.json", document.dump(2) + "\n");
  nlohmann::json scene_json =
      scene_to_json(scene.structure, run.environment.spheres(), certificate);
  scene_json["robot"] = robot_scene_json(scene.robot.model, run.spheres);
  set.add("scene.json", scene_json.dump(2) + "\n");
  add_sphere_set(set, run.environment.spheres(), certificate);  // the set's certificate
  add_plan_report(run, set);
  set.commit();
  std::printf(
      "outputs in %s/: plan.csv plan.json scene.json env_spheres.csv certificate.json "
      "report.html%s\n",
      args.out.c_str(), plan.solved() ? " joint_trajectory.yaml" : "");
  return plan.solved() ? 0 : 1;
}

}  // namespace

Command add_plan_command(CLI::App& parent) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* app = parent.add_subcommand(
      "plan",
      "Plan a collision-free joint motion from one configuration to another: every straight "
      "segment of it certified by the motion bound, with time stamps.");
  app->footer(
      "--from and --to take N comma-separated joint values (rad; deg with --deg), or 'home' for "
      "the scene's robot.home_deg. Give the goal as --to or as --to-target: a point and its "
      "outward normal; the goal is then the pose that aims the nozzle at it at the scene's task "
      "stand-off and within its cone (solved from --from, then from restarts), verified as the "
      "bridge job verifies its waypoints; plan.json's goal_target says how it came out. "
      "Outputs (one set): plan.csv (t_s, q1_deg..qN_deg, kind: "
      "start / planned / goal), plan.json (status, message, timings, per-segment certificates, "
      "duration), scene.json (structure, environment spheres, robot), env_spheres.csv and "
      "certificate.json (the certified environment, as for spherize), report.html (the motion in "
      "3D, one page that opens offline), joint_trajectory.yaml when planned (the motion as a ROS 2 "
      "trajectory_msgs/JointTrajectory). Time stamps use the "
      "scene's velocity_limits_deg_s / acceleration_limits_deg_s2 (docs/planning.md). Exit code "
      "0 when planned; 1 when no plan was found within the budget, the start or goal is "
      "outside the joint limits or in collision (the message names the robot sphere), or no "
      "verified pose aims at the --to-target.");
  args->scene.add_to(*app);
  args->robot_spheres.add_to(*app);
  app->add_option("--from", args->from, "start configuration: N comma-separated values, or home")
      ->required();
  CLI::Option* to =
      app->add_option("--to", args->to, "goal configuration: N comma-separated values, or home");
  app->add_option("--to-target", args->to_target,
                  "goal as a point to aim the nozzle at: x,y,z,nx,ny,nz (m, world frame; the "
                  "outward surface normal), at the scene's task stand-off and cone")
      ->excludes(to);
  app->add_flag("--deg", args->degrees, "--from and --to are in degrees (default: radians)");
  app->add_option("--seed", args->seed, "seed of the sampler (same seed, same plan)")
      ->check(app::whole_number_64())
      ->capture_default_str();
  app->add_option("--time-limit-ms", args->time_limit_ms, "planning budget (ms, > 0)")
      ->capture_default_str();
  app->add_option("--out", args->out, "output directory")->capture_default_str();
  return {app, [args] { return run_plan(*args); }};
}

}  // namespace sphereguard::cli
