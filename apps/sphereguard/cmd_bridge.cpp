// `sphereguard bridge`: the main job: a verified, certified joint trajectory for the cleaning path.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "out_path.hpp"
#include "scene_options.hpp"
#include "sphereguard/core/output_set.hpp"
#include "sphereguard/io/robot_sources.hpp"
#include "sphereguard/io/targets_file.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/job/clearance_groups.hpp"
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

// The views' smallest clearances (job/clearance_groups.hpp) as "key=value" words, wrapped under
// the label: the paper's d1..d7, or per moving link then flange and tip; every sphere's minimum
// stays in summary.json.
void print_clearances(const BridgeRun& run) {
  constexpr std::size_t kIndent = 25, kWidth = 100;
  std::string line = "  " + std::string("min clearance (m)");
  line.resize(kIndent, ' ');
  std::size_t column = kIndent;
  char word[160];
  for (const ClearanceGroup& group : clearance_groups(run)) {
    const double d = group_min_clearance(run, group);
    if (std::isfinite(d)) {
      std::snprintf(word, sizeof word, "%s=%.3f", group.key.c_str(), d);
    } else {
      std::snprintf(word, sizeof word, "%s=-", group.key.c_str());
    }
    const std::size_t length = std::strlen(word);
    if (column > kIndent && column + 1 + length > kWidth) {
      line += "\n" + std::string(kIndent, ' ');
      column = kIndent;
    }
    if (column > kIndent) {
      line += ' ';
      ++column;
    }
    line += word;
    column += length;
  }
  std::printf("%s\n", line.c_str());
  if (paper_distance_view(run)) return;
  int moving = 0, fixed = 0;
  for (const SphereLink& link : sphere_links(run)) {
    (link.moves ? moving : fixed) += static_cast<int>(link.spheres.size());
  }
  std::printf("%*s(smallest per moving link, %d spheres", static_cast<int>(kIndent), "", moving);
  if (fixed > 0) std::printf("; %d on links that never move left out", fixed);
  std::printf("; each sphere's in summary.json)\n");
}

void print_summary(const BridgeRun& run, const nlohmann::json& summary) {
  const SafetyCertificate& c = run.certificate;
  std::printf("sphereguard bridge: %s\n", run.scene.source.c_str());
  std::printf("  %-22s %zu spheres (R %.3f m, %s), guaranteed clearance %.2f mm >= Ds %.2f mm\n",
              "environment", run.environment.spheres().size(), c.env_radius, layout_name(c.layout),
              1e3 * c.guaranteed_clearance, 1e3 * c.safety);
  std::printf("  %-22s %zu spheres, smallest r = %.3f m (certified for r >= %.3f m)\n", "robot",
              run.spheres.spheres.size(), run.spheres.min_radius(), c.robot_radius);
  std::printf("  %-22s %d / %zu solved and verified\n", "waypoints", run.track.solved,
              run.track.waypoints.size());
  std::printf("  %-22s %d / %zu certified (%d intermediate points by the 10-deg rule)\n",
              "segments", run.track.segments_certified, run.track.segments.size(),
              summary["intermediate_points"].get<int>());
  std::printf("  %-22s %.1f deg%s\n", "largest joint step", run.track.max_joint_step * 180 / M_PI,
              run.track.backward ? " (path tracked from its end)" : "");
  print_clearances(run);
  std::printf("  %-22s aim %.2f mm, stand-off %.2f mm, cone %.1f deg\n", "worst pose errors",
              1e3 * summary["max_aim_error_m"].get<double>(),
              1e3 * summary["max_standoff_error_m"].get<double>(),
              summary["max_cone_angle_deg"].get<double>());
  std::printf("  %-22s %.1f ms (spherize %.1f ms)\n", "solve time", run.solve_ms, run.spherize_ms);
  for (const auto& group : summary["failure_groups"]) {  // repeated failures as waypoint ranges
    std::printf("  FAILED %s\n", group["message"].get<std::string>().c_str());
  }
  for (const auto& segment : summary["uncertified_segments"]) {
    if (!segment["checked"].get<bool>()) continue;  // listed below with the failed waypoints
    std::printf("  NOT CERTIFIED segment %d -> %d: %s\n", segment["from_waypoint"].get<int>(),
                segment["to_waypoint"].get<int>(), segment["reason"].get<std::string>().c_str());
  }
  for (const auto& group : summary["unchecked_segment_groups"]) {
    std::printf("  %s\n", group["message"].get<std::string>().c_str());
  }
  for (const auto& warning : summary["joint_step_warnings"]) {
    std::printf("  WARNING large joint step: %s\n", warning["message"].get<std::string>().c_str());
  }
  std::printf("%s", scan_additions_summary(run.scan_additions).c_str());
  std::printf("%s", scan_regions_summary(scan_regions(run.scan_additions)).c_str());
  std::printf("  %-22s %s\n", "verdict", summary["verdict"].get<std::string>().c_str());
}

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
  print_summary(run, summary);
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
  app->add_flag("--quiet", args->quiet, "no progress lines");
  return {app, [args] { return run_bridge(*args); }};
}

}  // namespace sphereguard::cli
