#pragma once
// `sphereguard replan`: a bridge run brought up to date with an updated scene (a new scan, an
// added object) by re-solving and re-planning only what the change broke (docs/changes.md).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "sphereguard/job/bridge_job.hpp"

namespace sphereguard {

/// What changed between a run's environment and the updated one, what it broke, and what was done.
struct ReplanChanges {
  std::size_t old_spheres = 0, new_spheres = 0;
  /// Environment spheres of the updated set with no sphere of the old set within kSameSphere:
  /// indices into the new run's environment spheres (sorted).
  std::vector<int> added;
  std::size_t removed = 0;  ///< old spheres with no new sphere within kSameSphere
  Vec3 added_min = Vec3::Zero(), added_max = Vec3::Zero();  ///< bounds of the added centres (m, W)
  /// The swept lookup (SweptIndex over the old executed motion, then recheck_candidates): rows of
  /// the old motion (configurations with a pose, in order) and the motions between them that it
  /// re-checked, and those that no longer hold in the updated environment.
  std::size_t motion_rows = 0, candidate_rows = 0, candidate_motions = 0;
  std::vector<int> broken_rows, broken_motions;  ///< row k; motion k: row k -> k + 1
  /// The same as labels: "home", "waypoint 53", "planned configuration 2 after home"; a motion
  /// as "waypoint 53 -> waypoint 54".
  std::vector<std::string> broken_row_labels, broken_motion_labels;
  /// 1-based cleaning waypoints whose pose collides now (from broken_rows), and those solved
  /// again (the broken ones, the ones that had failed, and any other that no longer verified).
  std::vector<int> broken_waypoints, resolved_waypoints;
  /// Kept poses that no longer verified although the lookup did not list them (0 unless the lookup
  /// is wrong; the full re-verification finds them regardless).
  int missed_by_lookup = 0;
  /// 1-based waypoints w of segments w -> w + 1 whose straight motion certified before the change
  /// and does not now.
  std::vector<int> broken_segments;
  std::vector<int> kept_motions;       ///< indices into the new run's planned: kept bit for bit
  std::vector<int> replanned_motions;  ///< indices into the new run's planned: planned now
  double diff_ms = 0.0;                ///< matching the two sphere sets
  double index_ms = 0.0;    ///< building the swept index of the old motion (once per run)
  double lookup_ms = 0.0;   ///< the candidates of the added spheres and their re-check
  double resolve_ms = 0.0;  ///< re-verifying every kept pose and re-solving the broken ones
  double recheck_ms = 0.0;  ///< re-certifying every segment and kept planned motion
  double plan_ms = 0.0;     ///< planning the motions that were not kept
};

/// Two environment spheres closer than this (m) are the same sphere in the diff (the float
/// offsets of a set are re-rounded when its index origin moves).
constexpr double kSameSphere = 1e-6;

/// The updated run and what changed.
struct ReplanResult {
  BridgeRun run;
  ReplanChanges changes;
  /// The old run's executed motion (its rows of trajectory.csv, rad), for the replan's report.
  std::vector<MotionRow> old_motion;
};

/// What a change breaks, and nothing more: spherizes `updated` (InputError when its environment
/// is not certified, or for another robot or cleaning path, as replan_bridge_run), compares its
/// spheres with old's and runs the swept lookup (changes up to lookup_ms). The run holds the
/// updated scene, environment and certificate only: no poses, no motions.
ReplanResult find_what_breaks(const BridgeRun& old, const Scene& updated);

/// Replans `old` (a run of run_bridge_job, or read_bridge_run) in `updated`: the same robot and
/// cleaning path, another structure. Spherizes the updated scene (InputError when its environment
/// is not certified), finds what the added spheres break with the swept lookup, re-solves the
/// broken waypoints warm from their old poses, re-verifies every kept pose and re-certifies every
/// segment and kept planned motion against the updated environment (so nothing is reported safe
/// that was not certified in it), and plans only the motions that are missing or no longer
/// certify. Poses and planned motions that still hold are kept bit for bit. InputError when the
/// updated scene has another robot (joint count or names) or another cleaning path.
ReplanResult replan_bridge_run(const BridgeRun& old, const Scene& updated,
                               const BridgeJobOptions& options);

/// A run read back from a bridge output directory (trajectory.csv, summary.json, env_spheres.csv
/// with certificate.json) for replanning in `scene`: its poses, failed waypoints, planned motions
/// and environment spheres; the waypoints' checks are not restored (replan_bridge_run redoes
/// them). InputError naming the file for a missing or malformed file, a run of another robot
/// (joint columns) or a trajectory that does not fit the summary.
BridgeRun read_bridge_run(const std::filesystem::path& dir, const Scene& scene,
                          const BridgeJobOptions& options);

/// summary.json's replan object: spheres added/removed, the added region, the lookup's counts and
/// what it found broken, the waypoints solved again, the segments broken, the motions kept and
/// planned, timings (docs/formats.md).
nlohmann::json replan_json(const ReplanResult& result);

/// The replan's outputs: the bridge outputs of result.run with summary.json's `replan` object and
/// added_spheres.csv (the added centres, m, W), into `set`.
void add_replan_outputs(const ReplanResult& result, OutputSet& set);

}  // namespace sphereguard
