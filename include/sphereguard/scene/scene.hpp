#pragma once
// A resolved scene: the structure, the environment-sphere parameters, the robot and the cleaning
// task, as the job, `check` and the planner take them (read from YAML by io/scene_file.hpp).
#include <string>

#include "sphereguard/geometry/structure.hpp"
#include "sphereguard/path/joint_steps.hpp"
#include "sphereguard/path/surface_path.hpp"
#include "sphereguard/pose/pose_problem.hpp"
#include "sphereguard/pose/task_options.hpp"
#include "sphereguard/robot/robot_config.hpp"
#include "sphereguard/spherize/spacing.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard {

/// Where each of R, r and Ds was given, for error messages ("FILE:LINE:COL: env_spheres.radius",
/// or a command-line option).
struct EnvSpheresSources {
  std::string radius = "env radius R", robot_radius = "robot radius r",
              safety = "safety distance Ds";
};

/// Environment-sphere parameters of a scene (metres).
struct EnvSpheresConfig {
  double radius = 0.02;         ///< R
  double robot_radius = 0.044;  ///< r, smallest robot sphere
  double safety = 0.006;        ///< Ds
  Layout layout = Layout::kHex;
  bool unit_check = true;                   ///< refuse R, r or Ds above 1 m (a likely unit mistake)
  double max_spheres = kDefaultMaxSpheres;  ///< spherize's limit on the estimated sphere count
  EnvSpheresSources sources;
};

/// Spherize options with the scene's R, r, Ds, layout and sphere limit (others at their defaults).
inline SpherizeOptions spherize_options(const EnvSpheresConfig& env) {
  SpherizeOptions options;
  options.env_radius = env.radius;
  options.robot_radius = env.robot_radius;
  options.safety = env.safety;
  options.layout = env.layout;
  options.max_spheres = env.max_spheres;
  return options;
}

/// Checks R, r and Ds together, naming where each was given: R > Ds, and (with unit_check) none
/// above 1 m (a hint for millimetres read as metres). InputError otherwise.
void check_env_spheres(const EnvSpheresConfig& env);

/// The cleaning task of a scene: the surface path and the pose problem's settings.
struct TaskConfig {
  SurfacePathSpec path;
  TaskOptions options;  ///< stand-off (m) and cone (rad) of every target
  PoseWeights weights;
  PoseTolerances tolerances;
  /// Joint steps between neighbouring waypoints above this are warned of (rad; 90 deg).
  double max_joint_step = kDefaultMaxJointStep;
  /// Path corners and waypoints farther than this from the structure are refused (m).
  double max_path_offset = 0.05;
};

/// A resolved scene: where it came from, the structure, the sphere parameters, robot and task.
struct Scene {
  std::string source = "<built-in scenes/bridge.yaml>";
  Structure structure;
  EnvSpheresConfig env;
  RobotConfig robot;
  bool has_task = false;  ///< false when the file has no `task` section
  TaskConfig task;
};

/// Gives the scene the user's targets as its cleaning path (replacing task.path's corners; the
/// task's other settings kept, their defaults when the scene had no task). InputError for fewer
/// than 2 targets or bad ones (make_surface_path).
void set_task_targets(Scene& scene, std::vector<PathTarget> targets);

}  // namespace sphereguard
