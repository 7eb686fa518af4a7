#pragma once
// Options shared by commands that load a scene: --scene and the environment-sphere overrides.
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "sphereguard/io/scene_file.hpp"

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

}  // namespace sphereguard::cli
