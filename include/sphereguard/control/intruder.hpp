#pragma once
// Obstacles the plan did not know (a hose, a bracket found late): a sphere or an oriented box whose
// centre follows a timed path, for the controller's simulation (docs/control.md). W; m, s.
#include <string>
#include <utility>
#include <vector>

#include "sphereguard/core/types.hpp"

namespace sphereguard {

/// An obstacle the plan did not know: a sphere or an oriented box whose centre follows a path.
struct Intruder {
  std::string name = "intruder";
  bool is_box = false;
  double radius = 0.0;               ///< sphere radius (m)
  Vec3 half_extents = Vec3::Zero();  ///< box half sides (m)
  Mat3 rotation = Mat3::Identity();  ///< box axes in W (fixed while it moves)
  double appears_s = 0.0;            ///< absent before this time (s): "found late"
  std::vector<double> t_s;           ///< times of the path points (s), increasing
  std::vector<Vec3> path;            ///< centre at those times (W, m); held before and after
};

/// InputError (naming the intruder and the field) for a non-positive size, an empty path, times
/// not increasing, or non-finite values.
void validate_intruder(const Intruder& intruder);

/// The intruder's centre (W, m) and velocity (m/s) at time t (s): linear between its path points,
/// held (velocity zero) before the first and after the last.
std::pair<Vec3, Vec3> intruder_state(const Intruder& intruder, double t);

}  // namespace sphereguard
