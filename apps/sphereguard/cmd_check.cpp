// `sphereguard check`: a given joint trajectory checked against the scene's certified environment.
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "out_path.hpp"
#include "scene_options.hpp"
#include "sphereguard/core/atomic_file.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/core/output_set.hpp"
#include "sphereguard/io/trajectory_check_json.hpp"
#include "sphereguard/io/trajectory_file.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/job/check_run.hpp"
#include "sphereguard/path/trajectory_check.hpp"
#include "sphereguard/report/html_report.hpp"
#include "sphereguard/robot/sphere_models.hpp"

namespace sphereguard::cli {

namespace {

struct CheckArgs {
  SceneOptions scene;
  std::string trajectory;
  RobotSpheresOption robot_spheres;
  std::string json;
  std::string out;  ///< report directory ("" = none)
};

// The report of the checked trajectory (the bridge job's page) and its files, as one output set.
void write_check_report(const Scene& scene, const RobotSpheres& spheres,
                        const std::optional<SphereModel>& model, SpherizeResult environment,
                        const JointTrajectory& trajectory, const TrajectoryCheck& check,
                        const nlohmann::json& report, const std::string& dir) {
  const BridgeRun run =
      checked_trajectory_run(scene, spheres, model.value_or(scene.robot.sphere_model),
                             std::move(environment), trajectory.configurations, check);
  OutputSet set(dir);
  add_checked_outputs(run, report, set);
  add_bridge_report(run, set);  // report.html, joints.svg, distances.svg
  set.commit();
  std::printf(
      "outputs in %s/: check.json env_spheres.csv certificate.json report.html joints.svg "
      "distances.svg%s\n",
      dir.c_str(), run.scan_additions.empty() ? "" : " scan_additions.csv");
}

// The trajectory of --trajectory: a file, or standard input for "-" (named "stdin" in messages).
JointTrajectory load_trajectory(const std::string& path, const RobotModel& model) {
  const std::vector<double> bounds = plausible_radians(model);
  const std::vector<std::string> names = joint_name_list(model);
  if (path != "-") return load_trajectory_csv(path, model.num_joints(), bounds, names);
  constexpr std::size_t kMaxBytes = std::size_t{64} << 20;  // as read_text_file
  std::string text;
  char buffer[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, stdin)) > 0) {
    text.append(buffer, n);
    if (text.size() > kMaxBytes) {
      throw InputError("stdin: trajectory CSV larger than " + std::to_string(kMaxBytes) + " bytes");
    }
  }
  return parse_trajectory_csv(text, "stdin", model.num_joints(), bounds, names);
}

int run_check(const CheckArgs& args) {
  check_out_file(args.json, "--json");
  if (!args.out.empty()) check_out_dir(args.out);
  const Scene scene = args.scene.resolve();
  const std::optional<SphereModel> model = args.robot_spheres.resolve();
  const RobotSpheres spheres = robot_spheres_for(scene.robot, model);
  const JointTrajectory trajectory = load_trajectory(args.trajectory, scene.robot.model);
  SpherizeResult environment = certified_environment(scene, spheres);
  const SphereIndex index(environment.spheres);
  PoseProblem problem{scene.robot.model, spheres, index, {}, {}, 1.0};
  problem.certified_robot_radius = environment.certificate.robot_radius;
  problem.structure = &scene.structure;  // names the part a colliding sphere touches
  const TrajectoryCheck check =
      check_trajectory(problem, trajectory.configurations, {}, scene.task.max_joint_step);
  const nlohmann::json report = trajectory_check_json(check, spheres);

  std::printf("sphereguard check: %s on %s\n",
              args.trajectory == "-" ? "stdin" : args.trajectory.c_str(), scene.source.c_str());
  std::printf("  %-22s %zu spheres, guaranteed clearance %.2f mm >= Ds %.2f mm\n", "environment",
              index.spheres().size(), 1e3 * environment.certificate.guaranteed_clearance,
              1e3 * environment.certificate.safety);
  std::printf("  %-22s %zu (%s in the file)\n", "configurations", check.configurations.size(),
              trajectory.degrees ? "degrees" : "radians");
  std::printf("  %-22s %d collision-free, %d within the joint limits\n", "", check.collision_free,
              check.in_limits);
  std::printf("  %-22s %d / %zu certified\n", "segments", check.certified, check.segments.size());
  if (!report["min_clearance_m"].is_null()) {
    std::printf("  %-22s %.4f m (configuration %d, %s)\n", "min clearance",
                report["min_clearance_m"].get<double>(),
                report["min_clearance_at"]["configuration"].get<int>(),
                report["min_clearance_at"]["sphere"].get<std::string>().c_str());
  }
  if (!check.refused.empty()) std::printf("  REFUSED %s\n", check.refused.c_str());
  for (std::size_t i = 0; i < check.configurations.size(); ++i) {
    const ConfigurationCheck& c = check.configurations[i];
    if (c.present && c.collision_free && c.joints_in_limits) continue;
    std::printf("  FAILED configuration %zu (line %d): %s\n", i + 1, trajectory.lines[i],
                c.present ? c.failure.c_str() : "no pose");
  }
  for (const auto& segment : report["per_segment"]) {
    if (segment["certified"].get<bool>()) continue;
    if (segment["checked"].get<bool>()) {
      std::printf("  NOT CERTIFIED segment %d -> %d: %s\n", segment["from"].get<int>(),
                  segment["to"].get<int>(), segment["failure"].get<std::string>().c_str());
    } else {  // never called uncertified: nothing was checked
      std::printf("  not checked: segment %d -> %d: %s\n", segment["from"].get<int>(),
                  segment["to"].get<int>(), segment["not_checked"].get<std::string>().c_str());
    }
  }
  for (const JointStepWarning& w : check.step_warnings) {
    std::printf("  WARNING large joint step: %s\n", w.message.c_str());
  }
  std::printf("  %-22s %s\n", "verdict", report["verdict"].get<std::string>().c_str());
  std::printf("%s", scan_regions_summary(scan_regions(environment.scan_additions)).c_str());
  if (!args.json.empty()) write_file_atomic(args.json, report.dump(2) + "\n");
  if (!args.out.empty()) {
    write_check_report(scene, spheres, model, std::move(environment), trajectory, check, report,
                       args.out);
  }
  return check.safe ? 0 : 1;
}

}  // namespace

Command add_check_command(CLI::App& parent) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* app = parent.add_subcommand(
      "check",
      "Check a joint trajectory from any planner: every configuration and the motion between "
      "neighbours against the scene's certified environment spheres.");
  app->footer(
      "The trajectory is CSV (a file, or - for standard input) with a header naming the joints "
      "q1..qN (rad) or q1_deg..qN_deg (deg), or by the robot model's joint names (e.g. a URDF's "
      "shoulder_pan_joint, or shoulder_pan_joint_deg); other columns are ignored, a row with "
      "empty joint cells is a missing pose (trajectory.csv of `sphereguard bridge` is such a "
      "file). Exit code 0 only when every configuration is collision-free and within the joint "
      "limits and every segment is certified; 1 otherwise.");
  args->scene.add_to(*app);
  app->add_option("--trajectory", args->trajectory, "joint trajectory CSV, - for stdin")
      ->required();
  args->robot_spheres.add_to(*app);
  app->add_option("--json", args->json, "also write the full result as JSON to this file");
  app->add_option("--out", args->out,
                  "also write the report (report.html, the bridge job's page for this trajectory, "
                  "with joints.svg, distances.svg) and check.json into this directory");
  return {app, [args] { return run_check(*args); }};
}

}  // namespace sphereguard::cli
