#pragma once
// The clearances a person reads (the distances plot, the report's summary, the terminal): the
// paper's d1..d7 for the paper's sphere model, else the smallest clearance of each moving link's
// spheres, then the flange and nozzle-tip points, so that a model of hundreds of spheres still
// gives a handful of columns. The files (distances.csv, summary.json) keep every sphere's column.
#include <cstddef>
#include <string>
#include <vector>

#include "sphereguard/job/bridge_job.hpp"

namespace sphereguard {

/// The robot spheres on one link.
struct SphereLink {
  int link = 0;      ///< 0 = base frame, k = frame after joint k
  std::string name;  ///< the scene's link name (scene.robot.frames), else "base" / "link<k>"
  std::vector<std::size_t> spheres;  ///< indices in run.spheres.spheres (d = index + 1), in order
  /// False for the base (link 0) and for a link behind joints that all have min == max: its
  /// spheres never move, so their clearance is the same at every waypoint.
  bool moves = false;
};

/// Every link that carries a robot sphere, in link order.
std::vector<SphereLink> sphere_links(const BridgeRun& run);

/// One column of the scaled views: the smallest of some columns of WaypointResult::distances.
struct ClearanceGroup {
  /// Short, for the terminal: "d1" (paper), the link's name, "flange_point", "tip".
  std::string key;
  /// "d1 shoulder" (paper), "link3 (12)" (a link and its sphere count), "flange point".
  std::string label;
  int link = -1;  ///< the link of a link group; -1 for a single column (paper, flange, tip)
  std::vector<std::size_t> columns;  ///< 0-based indices in WaypointResult::distances
};

/// True when the run's sphere model is the paper's (BridgeRun::sphere_model == kPaper): the views
/// then show the paper's d1..d7 (each of its five spheres is alone on its link, so these are also
/// its per-link minima).
bool paper_distance_view(const BridgeRun& run);

/// The columns the views show: for the paper's model d1..d7 (labels "d1 shoulder", ...,
/// "d7 nozzle tip"); otherwise one per moving link that carries spheres ("<link> (<count>)"),
/// then "flange point" and "nozzle tip". Spheres on links that never move are left out.
std::vector<ClearanceGroup> clearance_groups(const BridgeRun& run);

/// The group's smallest clearance at one waypoint (m): NaN when the waypoint is not solved or has
/// none of the group's columns. `closest`, when given, gets the column of that minimum.
double group_clearance(const WaypointResult& waypoint, const ClearanceGroup& group,
                       std::size_t* closest = nullptr);

/// The group's smallest clearance over the solved waypoints (m), +infinity when none is solved;
/// `closest`, when given, gets the column of that minimum.
double group_min_clearance(const BridgeRun& run, const ClearanceGroup& group,
                           std::size_t* closest = nullptr);

/// The name of distance column k (0-based): a robot sphere's name, "flange" or "nozzle tip".
std::string distance_column_name(const BridgeRun& run, std::size_t k);

}  // namespace sphereguard
