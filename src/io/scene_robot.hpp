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

/// task: path (corners, normals, corner_labels) or targets (a CSV file relative to base_dir, the
/// scene file's folder, or an inline list), waypoints, blend_length, standoff, cone_deg,
/// max_joint_step_deg, max_path_offset, weights, tolerances.
void read_task(const YamlReader& in, const YAML::Node& node, TaskConfig& task,
               const std::filesystem::path& base_dir);

}  // namespace sphereguard
