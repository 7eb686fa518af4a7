#pragma once
// The six seeded random cleaning paths of `sphereguard bench` on the default bridge (docs/design.md
// section 7), and their solution by the pose solver so that the benchmark's configurations are
// ones the arm really takes.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/path/path_tracker.hpp"
#include "sphereguard/path/surface_path.hpp"
#include "sphereguard/pose/pose_problem.hpp"

namespace sphereguard::peer {

/// A cleaning path on the default bridge and the warm start of its first waypoint (rad).
struct BenchPath {
  std::string name;  ///< what it cleans, e.g. "right web, vertical at x = 0.23"
  SurfacePathSpec spec;
  Eigen::VectorXd start;
};

/// Six paths on different faces, drawn from `seed` (the same seed gives the same paths):
/// 1 right web, vertical; 2 the A-F route on the left beam; 3 deck underside between the beams;
/// 4 right bottom flange, underside along the beam; 5 left web, horizontal; 6 the A-F route on the
/// right beam. Positions along the beams (x) and on the faces are random; every corner lies on the
/// real surface with its outward normal. `waypoints` per path (>= 2).
std::vector<BenchPath> random_bridge_paths(std::uint32_t seed, int waypoints = 88);

/// A path solved by track_path: the verified configurations of its solved waypoints.
struct SolvedPath {
  std::string name;
  int waypoints = 0;
  int solved = 0;
  bool collision_free = false;                  ///< every waypoint solved, every segment certified
  std::vector<Eigen::VectorXd> configurations;  ///< q of each solved waypoint, in path order (rad)
  double solve_ms = 0.0;
};

/// Solves `path` with the problem's robot and environment (standoff and cone from `options`).
SolvedPath solve_bench_path(const PoseProblem& problem, const BenchPath& path,
                            const TrackOptions& options);

}  // namespace sphereguard::peer
