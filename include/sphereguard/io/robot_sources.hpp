#pragma once
// Where a scene's robot comes from: a URDF chain, and its spheres from the paper's placement, the
// capsule covering, a URDF's sphere elements, generated coverings or a cuRobo-style YAML file.
#include <filesystem>
#include <string>

#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/io/urdf_robot.hpp"
#include "sphereguard/robot/geometry_spheres.hpp"
#include "sphereguard/robot/link_frames.hpp"

namespace sphereguard {

/// Makes `robot` the URDF arm: its model (keeping robot's X_WB and tool), link names and
/// collision geometry; model_kind "urdf"; urdfdom's warnings go to robot.notes.
void use_urdf_robot(RobotConfig& robot, const UrdfRobot& urdf);

/// Sets robot.sphere_model = kind and fills robot.spheres for "urdf" (the URDF's sphere elements)
/// or "generate" (spheres covering its collision geometry, with a sampled coverage report in
/// robot.notes); for "paper" and "covering" only checks that the model is a DH one. InputError
/// when the kind needs a URDF the robot lacks, finds no spheres, or names an unknown kind.
void set_robot_spheres(RobotConfig& robot, const std::string& kind,
                       const GenerateOptions& options = {});

/// The spheres a job uses for sphere model `kind` ("" = robot.sphere_model): paper_spheres or
/// covering_spheres of the DH
/// model (InputError for a URDF model, whose link frames are not the DH ones), or robot.spheres
/// when kind is the robot's own file-based sphere model. Validated against robot.model.
RobotSpheres robot_spheres_for(const RobotConfig& robot, const std::string& kind);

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
