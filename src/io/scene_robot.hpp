#pragma once
// Readers of a scene's `robot` and `task` sections (see docs/formats.md).
#include <yaml-cpp/yaml.h>

#include "io/yaml_reader.hpp"
#include "sphereguard/io/scene_file.hpp"

namespace sphereguard {

/// robot: model / base / dh / tool / spheres / start_deg; InputError naming file, line and key.
void read_robot(const YamlReader& in, const YAML::Node& node, RobotConfig& robot);

/// task: path (corners, normals), waypoints, blend_length, standoff, cone_deg, weights, tolerances.
void read_task(const YamlReader& in, const YAML::Node& node, TaskConfig& task);

}  // namespace sphereguard
