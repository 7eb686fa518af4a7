#pragma once
// Where a scene's robot comes from: a URDF chain, and spheres from a cuRobo-style YAML file; the
// spacing radius r for a robot's spheres. The sphere models themselves: robot/sphere_models.hpp.
#include <filesystem>
#include <string>

#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/io/urdf_robot.hpp"
#include "sphereguard/robot/geometry_spheres.hpp"
#include "sphereguard/robot/link_frames.hpp"
#include "sphereguard/robot/robot_config.hpp"
#include "sphereguard/robot/robot_spheres.hpp"

namespace sphereguard {

/// Makes `robot` the URDF arm: its model (keeping robot's X_WB and tool), link names and
/// collision geometry; model_kind kUrdf; urdfdom's warnings go to robot.notes.
void use_urdf_robot(RobotConfig& robot, const UrdfRobot& urdf);

/// set_robot_spheres (robot/sphere_models.hpp) after reading what `kind` needs from files: the
/// URDF's collision meshes for kGenerate (load_link_meshes, relative to robot.urdf_file).
void load_robot_spheres(RobotConfig& robot, SphereModel kind, const GenerateOptions& options = {});

/// The robot radius r that environment spheres checked against `spheres` are spaced for.
struct SpacingRadius {
  double radius = 0.0;  ///< min(env_spheres.robot_radius, the smallest of `spheres`) (m)
  std::string note;     ///< names both radii when they differ; empty when they agree
};

/// The r of the spacing rule for the scene's env_spheres and the robot `spheres` (docs/safety.md
/// section 1): the smaller of env.robot_radius and spheres.min_radius(), so that the certificate
/// covers every robot sphere. Used by spherize, the bridge job, check and the Python module.
SpacingRadius spacing_robot_radius(const EnvSpheresConfig& env, const RobotSpheres& spheres);

/// Parses a cuRobo-style sphere file: `collision_spheres: {link_name: [{center: [x, y, z],
/// radius: r}, ...]}` (m, centres in that link's frame), onto the chain through `frames`. Spheres
/// are named "<link>_<i>", in file order. InputError "<source>:<line>:<col>: key: ..." for an
/// unknown key, a wrong type, a link not on the chain or a radius <= 0.
RobotSpheres parse_curobo_spheres(const std::string& text, const std::string& source,
                                  const LinkFrames& frames);

/// Reads a cuRobo-style sphere file and calls parse_curobo_spheres.
RobotSpheres load_curobo_spheres(const std::filesystem::path& path, const LinkFrames& frames);

}  // namespace sphereguard
