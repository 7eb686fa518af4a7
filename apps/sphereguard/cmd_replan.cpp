// `sphereguard replan`: a bridge run brought up to date with an updated scene, re-solving and
// re-planning only what the change broke.
#include <cstdio>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "bridge_print.hpp"
#include "commands.hpp"
#include "out_path.hpp"
#include "scene_options.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/core/output_set.hpp"
#include "sphereguard/job/replan_job.hpp"
#include "sphereguard/report/replan_report.hpp"

namespace sphereguard::cli {

namespace {

struct ReplanArgs {
  std::string run;  ///< the old run's output directory
  SceneOptions scene;
  RobotSpheresOption robot_spheres;
  std::string out = "sphereguard-replan";
  bool list_broken = false;  ///< only list what the change breaks
};

// "3, 4, 5" of 1-based numbers, or "none".
std::string number_list(const std::vector<int>& numbers) {
  if (numbers.empty()) return "none";
  std::string out;
  for (const int n : numbers) out += (out.empty() ? "" : ", ") + std::to_string(n);
  return out;
}

// The change and the swept lookup's counts.
void print_lookup(const ReplanChanges& c) {
  std::printf("  %-22s %zu spheres added, %zu removed (%zu -> %zu)", "change", c.added.size(),
              c.removed, c.old_spheres, c.new_spheres);
  if (!c.added.empty()) {
    std::printf(", added within [%.3f, %.3f, %.3f] .. [%.3f, %.3f, %.3f] m", c.added_min.x(),
                c.added_min.y(), c.added_min.z(), c.added_max.x(), c.added_max.y(),
                c.added_max.z());
  }
  std::printf(
      "\n  %-22s %zu of %zu configurations and %zu motions re-checked, %zu and %zu broken "
      "(%.2f ms; the run's swept index %.2f ms)\n",
      "swept lookup", c.candidate_rows, c.motion_rows, c.candidate_motions, c.broken_rows.size(),
      c.broken_motions.size(), c.lookup_ms, c.index_ms);
}

// What the change breaks, one line each (the --list-broken output).
int print_broken(const ReplanResult& result) {
  const ReplanChanges& c = result.changes;
  std::printf("sphereguard replan --list-broken: %s\n", result.run.scene.source.c_str());
  print_lookup(c);
  for (const std::string& row : c.broken_row_labels) {
    std::printf("  BROKEN configuration %s: collides in the updated environment\n", row.c_str());
  }
  for (const std::string& motion : c.broken_motion_labels) {
    std::printf("  BROKEN motion %s: no longer certified\n", motion.c_str());
  }
  const bool none = c.broken_rows.empty() && c.broken_motions.empty();
  std::printf("  %-22s %s\n", "verdict",
              none ? "nothing the run does touches the change"
                   : "the run needs replanning (run without --list-broken)");
  return none ? 0 : 1;
}

void print_changes(const ReplanResult& result) {
  const ReplanChanges& c = result.changes;
  print_lookup(c);
  std::printf("  %-22s %s\n", "waypoints broken", number_list(c.broken_waypoints).c_str());
  std::printf("  %-22s %s (%.1f ms)\n", "waypoints solved again",
              number_list(c.resolved_waypoints).c_str(), c.resolve_ms);
  std::printf("  %-22s %s\n", "segments broken", number_list(c.broken_segments).c_str());
  std::printf("  %-22s %zu kept, %zu planned now (%.1f ms)\n", "planned motions",
              c.kept_motions.size(), c.replanned_motions.size(), c.plan_ms);
  if (c.missed_by_lookup > 0) {
    std::printf(
        "  WARNING the swept lookup missed %d broken waypoint(s); the full re-check "
        "found and re-solved them\n",
        c.missed_by_lookup);
  }
}

int run_replan(const ReplanArgs& args) {
  check_out_dir(args.out);
  std::error_code same_error;
  if (std::filesystem::equivalent(args.out, args.run, same_error)) {
    throw InputError("--out " + args.out +
                     " is the --run directory: write the updated run "
                     "elsewhere, so that the old one stays as it was");
  }
  const Scene scene = args.scene.resolve();
  BridgeJobOptions options;
  options.robot_spheres = args.robot_spheres.resolve();
  const BridgeRun old = read_bridge_run(args.run, scene, options);
  if (args.list_broken) return print_broken(find_what_breaks(old, scene));
  const ReplanResult result = replan_bridge_run(old, scene, options);
  const nlohmann::json summary = bridge_summary(result.run);
  print_bridge_summary(result.run, summary, "replan");
  print_changes(result);
  OutputSet set(args.out);
  add_replan_outputs(result, set);
  ReportOptions report;
  add_replan_report(result, set, report);
  set.commit();
  std::printf(
      "outputs in %s/: trajectory.csv distances.csv summary.json env_spheres.csv "
      "certificate.json scene.json added_spheres.csv report.html joints.svg distances.svg%s%s\n",
      args.out.c_str(), result.run.scan_additions.empty() ? "" : " scan_additions.csv",
      bridge_safe(result.run) ? " joint_trajectory.yaml" : "");
  return bridge_safe(result.run) ? 0 : 1;
}

}  // namespace

Command add_replan_command(CLI::App& parent) {
  auto args = std::make_shared<ReplanArgs>();
  CLI::App* app = parent.add_subcommand(
      "replan",
      "Bring a bridge run up to date with an updated scene (a new scan, an added object): "
      "re-solve and re-plan only what the change broke.");
  app->footer(
      "The updated scene must keep the run's robot and cleaning path; its structure may change. "
      "The environment spheres of the updated scene are compared with the run's "
      "(env_spheres.csv); a swept lookup lists the configurations and motions the added spheres "
      "can touch, and only those are re-checked. Broken waypoints are solved again, warm from "
      "their old poses; every kept pose, segment and planned motion is checked again against the "
      "updated environment, and a motion that no longer certifies is planned again. Untouched "
      "poses and motions are kept bit for bit. Outputs as `sphereguard bridge`, with "
      "summary.json's replan object and added_spheres.csv; report.html also shows the change "
      "(the added spheres in their own colour, the old motion beside the updated one, what "
      "changed). Exit code 0 only when the updated run is SAFE; 1 otherwise; 2 for bad input.");
  app->add_option("--run", args->run, "output directory of the `sphereguard bridge` run to update")
      ->required();
  args->scene.add_to(*app);
  args->robot_spheres.add_to(*app);
  app->add_option("--out", args->out, "output directory (not the --run directory)")
      ->capture_default_str();
  app->add_flag("--list-broken", args->list_broken,
                "only list the configurations and motions of the run that the change breaks "
                "(the swept lookup), write nothing; exit code 0 when nothing breaks, 1 otherwise");
  return {app, [args] { return run_replan(*args); }};
}

}  // namespace sphereguard::cli
