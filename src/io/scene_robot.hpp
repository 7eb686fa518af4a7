#pragma once
// Readers of a scene's `robot` and `task` sections (see docs/formats.md).
#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "io/yaml_reader.hpp"
#include "sphereguard/io/scene_file.hpp"

namespace sphereguard {

/// robot: model / base / dh / urdf / tool / spheres / start_deg; InputError naming file, line and
/// key. Files (urdf, curobo) are relative to base_dir, the scene file's folder.
void read_robot(const YamlReader& in, const YAML::Node& node, RobotConfig& robot,
                const std::filesystem::path& base_dir);

/// task: path (corners, normals), waypoints, blend_length, standoff, cone_deg, weights, tolerances.
void read_task(const YamlReader& in, const YAML::Node& node, TaskConfig& task);

}  // namespace sphereguard
