#pragma once
// Scene files (YAML, docs/formats.md): parsing into a Scene (scene/scene.hpp) with errors naming
// the file, line and key, and the built-in default scene.
#include <filesystem>
#include <string>

#include "sphereguard/plan/time_parameterization.hpp"
#include "sphereguard/scene/scene.hpp"

namespace sphereguard {

/// The built-in default scene: scenes/bridge.yaml, embedded in the library at build time.
Scene default_scene();

/// The text of the embedded scenes/bridge.yaml.
const char* default_scene_yaml();

/// Parses scene YAML text; `source` names it in errors ("file:line:column: key ...: expected ...").
Scene parse_scene(const std::string& text, const std::string& source);

/// The robot's joint speed and acceleration limits: the scene's robot.velocity_limits_deg_s and
/// robot.acceleration_limits_deg_s2 where given, else denso_vm6083_dynamics_limits() for the
/// built-in Denso and conservative_dynamics_limits(joints) for other models.
JointDynamicsLimits robot_dynamics_limits(const RobotConfig& robot);

/// Reads and parses a scene file; InputError naming the file, line and key on bad input.
Scene load_scene_file(const std::filesystem::path& path);

}  // namespace sphereguard
