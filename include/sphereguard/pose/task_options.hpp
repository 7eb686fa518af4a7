#pragma once
// How the nozzle is held at a cleaning target: the stand-off and the cone of approach, shared by
// a pose target, the path tracker and a scene's task.
#include <cmath>

namespace sphereguard {

/// The task's nozzle settings for every target of a path.
struct TaskOptions {
  double standoff = 0.10;           ///< wanted |t - p|, target to nozzle tip (m)
  double cone = 45.0 * M_PI / 180;  ///< largest angle between the nozzle axis z' and z = -n (rad)
};

}  // namespace sphereguard
