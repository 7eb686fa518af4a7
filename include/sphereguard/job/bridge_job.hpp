#pragma once
// The main job: spherize the scene, track its cleaning path with the robot, and summarise the
// result with a clear verdict. Output files are written by write_bridge_outputs.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "sphereguard/core/output_set.hpp"
#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/path/path_tracker.hpp"
#include "sphereguard/plan/motion_planner.hpp"
#include "sphereguard/plan/time_parameterization.hpp"
#include "sphereguard/robot/robot_config.hpp"
#include "sphereguard/robot/robot_spheres.hpp"
#include "sphereguard/spheres/sphere_index.hpp"
#include "sphereguard/spherize/scan_regions.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard {

/// Job settings on top of the scene.
struct BridgeJobOptions {
  /// Sphere model instead of the scene's (robot_spheres_for); nullopt = the scene's choice.
  std::optional<SphereModel> robot_spheres;
  TrackOptions track;  ///< its task (stand-off and cone) is the scene's task.options
  /// Lines from spherizing the scene (SpherizeOptions::progress; empty: silent).
  std::function<void(const std::string&)> spherize_progress;
  /// Plan home -> first waypoint, last waypoint -> home (when the scene has a home) and a motion
  /// around every segment whose straight motion is not certified (docs/bridge.md).
  bool plan_motions = true;
  /// The planner's settings; its segment checks use track.segments. A budget of 1 s a motion.
  PlanOptions plan = [] {
    PlanOptions options;
    options.time_limit_ms = 1000.0;
    return options;
  }();
};

/// A motion the job asked the planner for: home -> waypoint 1, waypoint w -> w + 1 around a
/// segment whose straight motion is not certified, or the last waypoint -> home.
struct PlannedMotion {
  int from_waypoint = 0;  ///< 1-based cleaning waypoint; 0 = home
  int to_waypoint = 0;    ///< 1-based cleaning waypoint; 0 = home
  /// Why the straight motion was not used ("" for the home motions, which are always planned).
  std::string straight_failure;
  MotionPlan plan;
};

/// One row of the executed motion (trajectory.csv): a configuration and what it is.
struct MotionRow {
  std::optional<Eigen::VectorXd> q;  ///< rad; nullopt for a failed waypoint
  const char* kind = "waypoint";     ///< "home", "waypoint" or "planned"
  int waypoint = 0;                  ///< 1-based cleaning waypoint of a "waypoint" row, else 0
  double t_s = -1.0;                 ///< time stamp (s), -1 for a row without a configuration
  int planned = -1;                  ///< index in BridgeRun::planned of a "planned" row, else -1
};

/// The outcome of `sphereguard check` on a trajectory planned elsewhere (job/check_run.hpp).
struct CheckedTrajectory {
  bool safe = false;
  std::string verdict;  ///< the check's one line, "SAFE: ..." or "UNSAFE: ..."
};

/// Everything the job produced, kept for the outputs and the report.
struct BridgeRun {
  Scene scene;
  RobotSpheres spheres;
  /// The sphere model `spheres` came from (BridgeJobOptions::robot_spheres, else the scene's).
  SphereModel sphere_model = SphereModel::kPaper;
  SafetyCertificate certificate;
  SphereIndex environment;
  std::vector<ScanAdditions> scan_additions;  ///< scan points off the CAD, per cloud (scene clouds)
  std::vector<Waypoint> path;
  TrackResult track;
  double spherize_ms = 0.0;
  double solve_ms = 0.0;               ///< path solve, verification and segment certification
  std::vector<PlannedMotion> planned;  ///< in path order: home motion first, then bridges, home
  double plan_ms = 0.0;                ///< all planning
  JointDynamicsLimits limits;          ///< the robot's (robot_dynamics_limits)
  std::vector<MotionRow> motion;       ///< the whole executed motion, with time stamps
  /// Set for a checked trajectory (checked_trajectory_run): nothing was solved or planned here,
  /// and bridge_safe and bridge_verdict return the check's outcome.
  std::optional<CheckedTrajectory> checked;
};

/// scene.json's robot object: name, joint_names, base, joints (X_PJ, X_JL, offset, limits in deg),
/// tool and spheres (as `sphereguard bridge` and `sphereguard plan` write it).
nlohmann::json robot_scene_json(const RobotModel& model, const RobotSpheres& spheres);

/// The scene's environment spheres, spaced for spacing_robot_radius(scene.env, spheres) (the r of
/// the spacing rule); InputError when their certificate is not safe. `progress` gets spherize's
/// lines (SpherizeOptions::progress; empty: silent).
SpherizeResult certified_environment(const Scene& scene, const RobotSpheres& spheres,
                                     const std::function<void(const std::string&)>& progress = {});

/// Spherizes run.scene for run.spheres (certified_environment): sets run.environment,
/// run.certificate, run.scan_additions, run.spherize_ms and run.scene.env.robot_radius (the r of
/// the spacing rule). InputError when the environment is not certified safe.
void spherize_run_environment(BridgeRun& run,
                              const std::function<void(const std::string&)>& progress = {});

/// Runs the job; InputError for bad scenes (no task, a stand-off beyond the arm's reach, a path
/// point farther than task.max_path_offset from the structure, unsafe sphere set, bad options).
BridgeRun run_bridge_job(const Scene& scene, const BridgeJobOptions& options);

/// The pose problem of the run's robot, sphere model and environment (what the job solves, checks
/// and plans in); it refers to `run`, which must outlive it.
PoseProblem bridge_pose_problem(const BridgeRun& run);

/// The job's planning stage on a tracked run: plans home -> waypoint 1 and the last waypoint ->
/// home (when the scene has a home) and a motion around every checked segment of run.track whose
/// straight motion is not certified, then sets run.planned, run.limits, run.plan_ms and run.motion.
/// run_bridge_job ends with it; call it again after changing run.track (e.g. recheck_segments in a
/// changed environment). A needed motion that `reuse` (an earlier run's planned motions) holds
/// solved, with the same ends (waypoint numbers and configurations, bit for bit), is kept instead
/// of planned again when it still certifies in run.environment (recertify_plan, which renews its
/// certificates). Returns the indices in run.planned of the kept motions.
std::vector<int> plan_bridge_motions(BridgeRun& run, const BridgeJobOptions& options,
                                     const std::vector<PlannedMotion>& reuse = {});

/// The planned motion bridging segment w -> w + 1 (0-based w), or nullptr when none was planned.
const PlannedMotion* bridge_for_segment(const BridgeRun& run, std::size_t w);

/// The label of a planned motion's end: "home" for 0, else "waypoint W" (1-based).
std::string planned_end_label(int waypoint);

/// True when every waypoint is solved and every motion is certified: each segment straight or by a
/// solved plan, and the home motions (when the scene has a home) solved; for a checked trajectory,
/// the check's safe.
bool bridge_safe(const BridgeRun& run);

/// summary.json: waypoints, solved, collision_free, segments_certified, min_clearance_m (d1..),
/// sphere_model, min_clearance_by_link (every link carrying spheres: the smallest clearance of its
/// spheres, which one, whether the link moves; job/clearance_groups.hpp),
/// max_joint_step_deg, max_aim_error_m, max_standoff_error_m, max_cone_angle_deg,
/// joint_limits_respected, solve_time_ms, failed_waypoints, failure_groups (consecutive failures of
/// one kind as waypoint ranges), uncertified_segments (with the reason), unchecked_segment_groups,
/// joint_step_warnings (steps above scene.task.max_joint_step), scan_additions (off-CAD points per
/// cloud), scan_regions (scan_regions_json of scan_regions(run.scan_additions)), planned_segments
/// (the count) and planned_motions, duration_s, motions_certified, verdict (docs/formats.md).
nlohmann::json bridge_summary(const BridgeRun& run);

/// summary.json's scan_regions: [{cloud, points, max_deviation_m, farthest, min, max, size_m}]
/// (m, W), one a region of scan_regions.
nlohmann::json scan_regions_json(const std::vector<ScanRegion>& regions);

/// One line: "SAFE: ..." or "UNSAFE: ..." naming what failed; UNSAFE whenever a robot sphere is
/// smaller than the certificate's robot_radius; for a checked trajectory, the check's verdict.
std::string bridge_verdict(const BridgeRun& run);

/// Stages trajectory.csv, distances.csv, summary.json, env_spheres.csv, certificate.json (with
/// sphere_file) and scene.json (with robot and path) in `set`; scan_additions.csv too when the
/// scene has clouds and boxes.
void add_bridge_outputs(const BridgeRun& run, OutputSet& set);

/// add_bridge_outputs into a new OutputSet for dir, committed: dir then holds this run's set
/// (docs/formats.md, "Output sets"); IoError when it cannot be written.
void write_bridge_outputs(const BridgeRun& run, const std::filesystem::path& dir);

}  // namespace sphereguard
