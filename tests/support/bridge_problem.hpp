#pragma once
// The default bridge's pose problem for the tests: the Denso with the paper's spheres and the
// environment spheres of the default structure (built once per test program by its user).
#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/pose/pose_problem.hpp"
#include "sphereguard/robot/robot_spheres.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard::testing {

struct BridgeProblem {
  RobotModel robot = denso_vm6083();
  RobotSpheres spheres = paper_spheres(robot);
  SphereIndex env{spherize(default_bridge_structure(), {}).spheres};
  PoseProblem problem{robot, spheres, env, {}, {}, 1.0};
};

}  // namespace sphereguard::testing
