// Example: one nozzle pose for the default bridge job's scene: the nozzle aimed at a target point
// against the surface's outward normal, at the task's stand-off and inside its cone, collision-free
// against the certified environment spheres (Levenberg-Marquardt on f0..f5, then verified).
// Usage: solve_pose [x y z nx ny nz] (m, world frame); exit code 0 solved, 1 no pose, 2 bad input.
#include <cstdio>
#include <cstdlib>
#include <random>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/pose/pose_solver.hpp"
#include "sphereguard/robot/sphere_models.hpp"

namespace sg = sphereguard;

int main(int argc, char** argv) try {
  double v[6] = {0.0, 0.76, 0.50, 0.0, 0.0, -1.0};  // the flange's underside, facing down
  if (argc != 1 && argc != 7) {
    std::fprintf(stderr, "usage: %s [x y z nx ny nz]\n", argv[0]);
    return 2;
  }
  for (int k = 1; k < argc; ++k) v[k - 1] = std::strtod(argv[k], nullptr);

  const sg::Scene scene = sg::default_scene();  // scenes/bridge.yaml; load_scene_file for others
  const sg::RobotSpheres spheres = sg::robot_spheres_for(scene.robot);  // the paper's five
  const sg::SpherizeResult environment = sg::certified_environment(scene, spheres);
  const sg::SphereIndex index(environment.spheres);
  sg::PoseProblem problem{scene.robot.model,     spheres, index, scene.task.weights,
                          scene.task.tolerances, 1.0};
  problem.certified_robot_radius = environment.certificate.robot_radius;
  problem.structure = &scene.structure;  // names the part a colliding sphere touches

  sg::PoseTarget target;
  target.target = sg::Vec3(v[0], v[1], v[2]);
  target.normal = sg::Vec3(v[3], v[4], v[5]).normalized();
  target.task = scene.task.options;  // stand-off 0.10 m, cone 45 deg
  sg::PoseWorkspace ws = sg::make_pose_workspace(problem);
  std::mt19937 rng(1);
  const sg::PoseResult pose = sg::solve_pose_cold(problem, target, {}, 16, rng, ws);

  std::printf("target: %.9f %.9f %.9f normal %.9f %.9f %.9f\n", target.target.x(),
              target.target.y(), target.target.z(), target.normal.x(), target.normal.y(),
              target.normal.z());
  std::printf("success: %s\n", pose.success ? "yes" : "no");
  if (!pose.success) std::printf("failure: %s\n", pose.verification.failure.c_str());
  std::printf("q:");
  for (int j = 0; j < pose.q.size(); ++j) std::printf(" %.12f", pose.q[j]);
  std::printf("\naim error: %.9f standoff error %.9f min clearance %.9f iterations %d\n",
              pose.verification.aim_error, pose.verification.standoff_error,
              pose.verification.min_clearance, pose.iterations);
  return pose.success ? 0 : 1;
} catch (const sg::InputError& e) {
  std::fprintf(stderr, "solve_pose: %s\n", e.what());
  return 2;
}
