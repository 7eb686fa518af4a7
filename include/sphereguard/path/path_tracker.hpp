#pragma once
// Solves a cleaning path waypoint by waypoint (warm-started), then checks every segment between
// consecutive solved waypoints: the paper's intermediate points where a joint moves > 10 deg, and
// the certified motion bound (segment_check.hpp). Nothing is reported safe that was not checked.
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "sphereguard/path/segment_check.hpp"
#include "sphereguard/path/surface_path.hpp"
#include "sphereguard/pose/pose_solver.hpp"
#include "sphereguard/pose/task_options.hpp"

namespace sphereguard {

/// Tracker settings.
struct TrackOptions {
  PoseSolverOptions solver;
  SegmentCheckOptions segments;
  double intermediate_step = 10.0 * M_PI / 180;  ///< the paper's rule: a check every 10 deg (rad)
  int restarts = 24;  ///< extra seeds tried when the warm-started solve fails
  unsigned seed = 1;  ///< random restarts are reproducible
  /// Also track the path from its last waypoint back to its first (warm-started from the forward
  /// pass's end) when the forward pass is not collision-free or its largest joint step exceeds
  /// `smooth_step`; the better pass is kept (collision-free first, then the smaller largest step).
  bool bidirectional = true;
  double smooth_step = 45.0 * M_PI / 180;  ///< rad
  TaskOptions task;                        ///< stand-off and cone of every waypoint's target
  /// Called after each waypoint: (waypoints done in this pass, total, pass runs backward).
  std::function<void(int, int, bool)> progress;
};

/// One waypoint: the verified pose or the reason it failed, and the distances d1..d7 (m).
struct WaypointResult {
  Eigen::VectorXd q;  ///< rad; the last iterate when not solved
  bool solved = false;
  std::string failure;  ///< empty when solved
  PoseVerification verification;
  std::vector<double> distances;  ///< d1..dk robot-sphere clearances, then flange point, nozzle tip
  int attempts = 0;               ///< solves tried (1 = the warm start worked)
  SolveSummary solver;            ///< the summary of the solve whose pose is reported
};

/// One segment between waypoints w and w + 1.
struct SegmentResult {
  bool checked = false;         ///< both ends solved, so the segment was examined
  bool certified = false;       ///< motion bound holds on the whole segment
  double max_joint_step = 0.0;  ///< largest |dq_j| (rad)
  int intermediate_points = 0;  ///< paper's rule: points added where a joint moves > 10 deg
  bool intermediate_collision_free = false;
  SegmentCheck check;
};

/// The whole path.
struct TrackResult {
  std::vector<WaypointResult> waypoints;
  std::vector<SegmentResult> segments;
  int solved = 0;
  int segments_certified = 0;
  double max_joint_step = 0.0;  ///< rad, over checked segments
  bool collision_free = false;  ///< every waypoint solved and every segment certified
  bool backward = false;        ///< the kept pass ran from the last waypoint to the first
};

/// Distances d1..d7 at q: robot-sphere clearances, then the flange centre and the nozzle tip as
/// points (signed distance to the virtual surface), metres.
std::vector<double> waypoint_distances(const PoseProblem& problem, const Eigen::VectorXd& q,
                                       PoseWorkspace& ws);

/// Solves one target: LM warm-started from `warm`, then options.restarts more seeds (perturbations
/// of it, then random configurations drawn from rng) until one verifies. The pose is reported as
/// the turn equivalent (nearest_turns) nearest `warm`, verified at the angles reported; when none
/// verifies, the lowest-cost attempt with its failure and why its solver stopped. `distances` is
/// left empty.
WaypointResult solve_waypoint(const PoseProblem& problem, const PoseTarget& target,
                              const Eigen::VectorXd& warm, const TrackOptions& options,
                              std::mt19937& rng, PoseWorkspace& ws);

/// Tracks the path from q_start (the first waypoint's warm start). Each solved waypoint is reported
/// as the turn equivalent (nearest_turns) nearest the previous one in the pass (q_start first).
TrackResult track_path(const PoseProblem& problem, const std::vector<Waypoint>& path,
                       const Eigen::VectorXd& q_start, const TrackOptions& options);

/// Checks every segment of `track` again against problem.environment, keeping its poses (the
/// intermediate points and the certified motion bound, as track_path does): for an environment that
/// changed after the path was tracked. Recomputes segments, segments_certified, max_joint_step and
/// collision_free; the waypoints (and their distances) are left as they are.
void recheck_segments(const PoseProblem& problem, TrackResult& track, const TrackOptions& options);

/// Brings the waypoints of `track` (tracked along `path`) up to date with problem.environment, an
/// environment that changed after the path was tracked: the waypoints in `resolve` (0-based), and
/// every other one that no longer verifies, are solved again, warm-started from their previous
/// pose when it was solved, else from the nearest solved neighbour's (or their own last iterate).
/// Every other pose is kept as it is (bit for bit) and verified again, with its distances. Updates
/// `solved`; the segments are left as they are (recheck_segments). Returns the waypoints solved
/// again (sorted). InputError when `resolve` names a waypoint outside the track.
std::vector<int> update_waypoints(const PoseProblem& problem, const std::vector<Waypoint>& path,
                                  TrackResult& track, const std::vector<int>& resolve,
                                  const TrackOptions& options);

}  // namespace sphereguard
