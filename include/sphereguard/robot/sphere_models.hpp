#pragma once
// A robot's sphere models made from what was read: the paper's or the covering spheres on the
// Denso DH frames, a URDF's sphere elements, spheres generated over its collision geometry, and
// the spheres a job uses for a sphere model (validated against the robot's model).
#include <optional>

#include "sphereguard/robot/geometry_spheres.hpp"
#include "sphereguard/robot/robot_config.hpp"
#include "sphereguard/robot/robot_spheres.hpp"

namespace sphereguard {

/// Sets robot.sphere_model = kind and fills robot.spheres for kUrdf (the URDF's sphere elements)
/// or kGenerate (spheres covering its collision geometry, whose meshes must be loaded first with
/// load_link_meshes; a sampled coverage report goes to robot.notes); for kPaper and kCovering only
/// checks that the model is the Denso's DH one. InputError when the kind needs a URDF the robot
/// lacks, finds no spheres, or is kList / kCurobo (given as spheres, not made).
void set_robot_spheres(RobotConfig& robot, SphereModel kind, const GenerateOptions& options = {});

/// The spheres a job uses for sphere model `kind` (nullopt = robot.sphere_model): paper_spheres
/// or covering_spheres of the DH model (InputError for a URDF model, whose link frames are not the
/// DH ones), or robot.spheres when kind is the robot's own file-based sphere model. Validated
/// against robot.model.
RobotSpheres robot_spheres_for(const RobotConfig& robot,
                               std::optional<SphereModel> kind = std::nullopt);

}  // namespace sphereguard
