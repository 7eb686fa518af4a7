#pragma once
// Options shared by commands that load a scene: --scene, the environment-sphere overrides and
// --robot-spheres.
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/robot/robot_config.hpp"

namespace sphereguard::cli {

/// --scene FILE plus overrides of the scene's env_spheres values (unset ones keep the scene's).
struct SceneOptions {
  std::string scene_file;
  std::optional<double> env_radius, robot_radius, safety;
  std::optional<std::string> layout;
  bool no_unit_check = false;
  std::optional<double> max_spheres;

  /// Registers the options on `app`.
  void add_to(CLI::App& app);
  /// Loads the scene (or the default one), applies the overrides and checks R, r and Ds
  /// (check_env_spheres); InputError on bad input.
  Scene resolve() const;
};

/// --robot-spheres NAME: a sphere model instead of the scene's (robot_spheres_for).
struct RobotSpheresOption {
  std::optional<std::string> name;

  /// Registers the option on `app`.
  void add_to(CLI::App& app);
  /// The model named (nullopt when not given); InputError naming --robot-spheres and the
  /// accepted names for an unknown one.
  std::optional<SphereModel> resolve() const;
};

}  // namespace sphereguard::cli
