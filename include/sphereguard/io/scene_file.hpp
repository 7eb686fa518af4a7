#pragma once
// Scene files (YAML): the structure and the environment-sphere parameters. See docs/formats.md.
#include <filesystem>
#include <string>

#include "sphereguard/geometry/structure.hpp"
#include "sphereguard/spherize/spacing.hpp"

namespace sphereguard {

/// Environment-sphere parameters of a scene (metres).
struct EnvSpheresConfig {
  double radius = 0.02;         ///< R
  double robot_radius = 0.044;  ///< r, smallest robot sphere
  double safety = 0.006;        ///< Ds
  Layout layout = Layout::kHex;
};

/// A resolved scene: where it came from, the structure and the sphere parameters.
struct Scene {
  std::string source = "<built-in default bridge>";
  Structure structure;
  EnvSpheresConfig env;
};

/// The built-in default bridge scene (DESIGN.md section 6) with the paper's R, r and Ds.
Scene default_scene();

/// Parses scene YAML text; `source` names it in errors ("file:line:column: key ...: expected ...").
Scene parse_scene(const std::string& text, const std::string& source);

/// Reads and parses a scene file; InputError naming the file, line and key on bad input.
Scene load_scene_file(const std::filesystem::path& path);

}  // namespace sphereguard
