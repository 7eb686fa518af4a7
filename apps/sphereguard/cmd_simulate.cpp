// `sphereguard simulate`: the bridge job's planned run executed under the reactive controller
// while intruders move into the arm's way (docs/control.md, "Simulation").
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "out_path.hpp"
#include "scene_options.hpp"
#include "sphereguard/core/output_set.hpp"
#include "sphereguard/io/intruder_file.hpp"
#include "sphereguard/io/sphere_set_file.hpp"
#include "sphereguard/job/simulate_job.hpp"
#include "sphereguard/report/simulation_report.hpp"

namespace sphereguard::cli {

namespace {

struct SimulateArgs {
  SceneOptions scene;
  RobotSpheresOption robot_spheres;
  std::string intruder;
  SimulateOptions options;
  bool no_avoid = false;
  bool no_replan = false;
  std::string out = "sphereguard-sim";
};

int run_simulate(SimulateArgs args) {
  check_out_dir(args.out);
  validate_simulate_options(args.options);  // before the bridge run is planned
  const Scene scene = args.scene.resolve();
  for (const std::string& note : scene.robot.notes)
    std::fprintf(stderr, "note: %s\n", note.c_str());
  const std::vector<Intruder> intruders = load_intruder_file(args.intruder);
  BridgeJobOptions job;
  job.robot_spheres = args.robot_spheres.resolve();
  std::fprintf(stderr, "planning the bridge run ...\n");
  const BridgeRun run = run_bridge_job(scene, job);
  args.options.avoid = !args.no_avoid;
  args.options.controller.safety = run.certificate.safety + args.options.controller.env_margin;
  std::fprintf(stderr, "simulating at %.0f Hz ...\n", args.options.rate_hz);
  const SimulationResult result = args.no_replan
                                      ? simulate_bridge_run(run, intruders, args.options)
                                      : simulate_with_replan(run, intruders, args.options);
  std::printf("sphereguard simulate: %s with %s (%zu intruder%s)\n", scene.source.c_str(),
              args.intruder.c_str(), intruders.size(), intruders.size() == 1 ? "" : "s");
  std::printf("  %-22s %zu control steps, %.2f s\n", "simulated", result.samples.size(),
              result.samples.empty() ? 0.0 : result.samples.back().t_s);
  char intruder[48] = "none present";
  if (!std::isinf(result.min_intruder_clearance)) {
    std::snprintf(intruder, sizeof intruder, "%.1f mm", 1e3 * result.min_intruder_clearance);
  }
  std::printf("  %-22s %.1f mm to the environment spheres, %s to an intruder\n", "closest",
              1e3 * result.min_env_clearance, intruder);
  std::printf("  %-22s %.1f mm (%zu deviation(s))\n", "largest tip deviation",
              1e3 * result.max_tip_deviation, result.deviations.size());
  if (result.handover) {
    std::printf("  %-22s %s\n", result.handover->succeeded ? "replan" : "replan not possible",
                result.handover->message.c_str());
  }
  std::printf("  %-22s %s\n", "verdict", result.verdict.c_str());
  OutputSet set(args.out);
  set.add("simulation.csv", simulation_csv(result));
  set.add("simulation.json", simulation_summary_json(result, args.options));
  set.add("report.html", simulation_report_html(result, run, args.intruder));
  add_sphere_set(set, run.environment.spheres(), run.certificate);
  set.commit();
  std::printf(
      "outputs in %s/: simulation.csv simulation.json report.html env_spheres.csv "
      "certificate.json\n",
      args.out.c_str());
  return result.verdict.rfind("SAFE", 0) == 0 ? 0 : 1;
}

}  // namespace

Command add_simulate_command(CLI::App& parent) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* app = parent.add_subcommand(
      "simulate",
      "Execute the bridge job's planned run under the reactive controller while intruders (a "
      "sphere or a box found late) move into the arm's way: a log at the control rate and a "
      "verdict.");
  app->footer(
      "The arm tracks the certified trajectory; velocity dampers keep every robot sphere off the "
      "environment spheres and at least Ds (+ 1 mm) from each intruder; the trajectory's clock "
      "pauses while the arm is pushed more than --pause-rad off it, and after --stop-after-s "
      "paused the arm stops (blocked); intruders that then stand still join the scene and "
      "`replan` takes over (unless --no-replan). A reactive motion is not certified. "
      "Outputs (one set): simulation.csv (t_s, ref_t_s, q1_deg..qN_deg, env_clearance_m, "
      "intruder_clearance_m, joint_error_rad, tip_deviation_m, dampers, state), simulation.json "
      "(the summary and verdict), report.html (the clearances and the deviation over time), "
      "env_spheres.csv and certificate.json. Intruder file format: docs/formats.md. Exit code 0 "
      "when SAFE (completed, every clearance kept); 1 when stopped or a clearance was not kept.");
  args->scene.add_to(*app);
  args->robot_spheres.add_to(*app);
  app->add_option("--intruder", args->intruder, "intruder file (YAML, docs/formats.md)")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--rate-hz", args->options.rate_hz, "control rate (1/s)")->capture_default_str();
  app->add_option("--pause-rad", args->options.pause_rad,
                  "pause the trajectory while |q_ref - q| exceeds this (rad)")
      ->capture_default_str();
  app->add_option("--stop-after-s", args->options.stop_after_s,
                  "paused this long (s): stop, blocked")
      ->capture_default_str();
  app->add_option("--from-s", args->options.start_s, "start at this time of the trajectory (s)")
      ->capture_default_str();
  app->add_option("--to-s", args->options.end_s,
                  "end at this time of the trajectory (s; default its end)");
  app->add_flag("--no-replan", args->no_replan,
                "stop when blocked; without it, when the arm stops before intruders that stand "
                "still, `replan` takes over: they join the scene, the run is replanned around "
                "them and the arm continues on a certified motion to the next waypoint");
  app->add_flag("--no-avoid", args->no_avoid,
                "do not tell the controller about the intruders (a control run: the arm is hit)");
  app->add_option("--out", args->out, "output directory")->capture_default_str();
  return {app, [args] { return run_simulate(*args); }};
}

}  // namespace sphereguard::cli
