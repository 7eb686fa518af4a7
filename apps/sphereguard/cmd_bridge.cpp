// `sphereguard bridge`: the main job: a verified, certified joint trajectory for the cleaning path.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "bridge_print.hpp"
#include "commands.hpp"
#include "out_path.hpp"
#include "progress_lines.hpp"
#include "scene_options.hpp"
#include "sphereguard/core/output_set.hpp"
#include "sphereguard/io/robot_sources.hpp"
#include "sphereguard/io/targets_file.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/report/html_report.hpp"

namespace sphereguard::cli {

namespace {

struct BridgeArgs {
  SceneOptions scene;
  RobotSpheresOption robot_spheres;
  std::string targets;  ///< a targets CSV replacing the scene's path ("" = the scene's)
  std::string out = "sphereguard-out";
  bool quiet = false;
};

int run_bridge(const BridgeArgs& args) {
  check_out_dir(args.out);
  Scene scene = args.scene.resolve();
  if (!args.targets.empty()) set_task_targets(scene, load_targets_csv(args.targets));
  for (const std::string& note : scene.robot.notes)
    std::fprintf(stderr, "note: %s\n", note.c_str());
  BridgeJobOptions options;
  options.robot_spheres = args.robot_spheres.resolve();
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  if (!args.quiet) {
    options.spherize_progress = delayed_progress();
    options.track.progress = [tty](int done, int total, bool backward) {
      if (tty) {
        std::fprintf(stderr, "\rsolving waypoint %d/%d%s   ", done, total,
                     backward ? " (backward)" : "");
        if (done == total) std::fprintf(stderr, "\n");
      } else if (done == total || done % 22 == 0) {
        std::fprintf(stderr, "solved %d/%d waypoints%s\n", done, total,
                     backward ? " (backward)" : "");
      }
    };
  }
  const BridgeRun run = run_bridge_job(scene, options);
  const std::string spacing = spacing_robot_radius(scene.env, run.spheres).note;
  if (!spacing.empty()) std::printf("note: %s\n", spacing.c_str());
  const nlohmann::json summary = bridge_summary(run);
  print_bridge_summary(run, summary, "bridge");
  OutputSet set(args.out);  // the job's files and the report as one set (docs/formats.md)
  add_bridge_outputs(run, set);
  add_bridge_report(run, set);  // report.html, joints.svg, distances.svg
  set.commit();
  std::printf(
      "outputs in %s/: trajectory.csv distances.csv summary.json env_spheres.csv "
      "certificate.json scene.json report.html joints.svg distances.svg%s%s\n",
      args.out.c_str(), run.scan_additions.empty() ? "" : " scan_additions.csv",
      bridge_safe(run) ? " joint_trajectory.yaml" : "");
  return bridge_safe(run) ? 0 : 1;
}

}  // namespace

Command add_bridge_command(CLI::App& parent) {
  auto args = std::make_shared<BridgeArgs>();
  CLI::App* app = parent.add_subcommand(
      "bridge",
      "Plan the cleaning path: verified poses, certified segments and a safe/unsafe verdict.");
  app->footer(
      "Exit code 0 only when every waypoint is solved and verified and every segment between "
      "waypoints is certified collision-free; 1 otherwise (the outputs are still written and the "
      "verdict says what failed).");
  args->scene.add_to(*app);
  args->robot_spheres.add_to(*app);
  app->add_option("--targets", args->targets,
                  "your own targets instead of the scene's path: CSV with columns x,y,z,nx,ny,nz "
                  "(m, world frame) and optionally name,segment");
  app->add_option("--out", args->out, "output directory")->capture_default_str();
  app->add_flag(
      "--quiet", args->quiet,
      "no progress lines (waypoints solved; the mesh certificate of a run over a second)");
  return {app, [args] { return run_bridge(*args); }};
}

}  // namespace sphereguard::cli
