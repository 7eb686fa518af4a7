// Example: check a joint trajectory from any planner as `sphereguard check` does: every
// configuration (joint limits, collisions) and every straight joint-space motion between
// neighbours, against the default bridge's certified environment spheres.
// Usage: check_trajectory TRAJECTORY.csv (columns q1..q6 in rad, or q1_deg..q6_deg;
// docs/formats.md) Exit code 0 safe, 1 unsafe, 2 bad input.
#include <cmath>
#include <cstdio>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/io/trajectory_file.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/path/trajectory_check.hpp"
#include "sphereguard/robot/sphere_models.hpp"

namespace sg = sphereguard;

int main(int argc, char** argv) try {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s TRAJECTORY.csv\n", argv[0]);
    return 2;
  }
  const sg::Scene scene = sg::default_scene();
  const sg::RobotModel& robot = scene.robot.model;
  const sg::JointTrajectory trajectory = sg::load_trajectory_csv(
      argv[1], robot.num_joints(), sg::plausible_radians(robot), sg::joint_name_list(robot));
  const sg::RobotSpheres spheres = sg::robot_spheres_for(scene.robot);
  const sg::SpherizeResult environment = sg::certified_environment(scene, spheres);
  const sg::SphereIndex index(environment.spheres);
  sg::PoseProblem problem{robot, spheres, index, {}, {}, 1.0};
  problem.certified_robot_radius = environment.certificate.robot_radius;
  problem.structure = &scene.structure;

  const sg::TrajectoryCheck check =
      sg::check_trajectory(problem, trajectory.configurations, {}, scene.task.max_joint_step);
  std::printf("configurations: %zu collision-free %d in limits %d\n", check.configurations.size(),
              check.collision_free, check.in_limits);
  std::printf("segments: %zu certified %d\n", check.segments.size(), check.certified);
  double min_clearance = INFINITY;  // over the present configurations (m)
  std::size_t at = 0;
  for (std::size_t c = 0; c < check.configurations.size(); ++c) {
    const sg::ConfigurationCheck& config = check.configurations[c];
    if (!config.present) continue;
    if (config.min_clearance < min_clearance) {
      min_clearance = config.min_clearance;
      at = c + 1;
    }
    if (!config.collision_free || !config.joints_in_limits) {
      std::printf("configuration %zu: %s\n", c + 1, config.failure.c_str());
    }
  }
  std::printf("min clearance: %.9f at configuration %zu\n", min_clearance, at);
  std::printf("verdict: %s\n", sg::trajectory_verdict(check).c_str());
  return check.safe ? 0 : 1;
} catch (const sg::InputError& e) {
  std::fprintf(stderr, "check_trajectory: %s\n", e.what());
  return 2;
}
