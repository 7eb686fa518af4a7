#pragma once
// MoveIt planning-scene text files (.scene, as MoveIt's "Export scene geometry" writes them) read
// as structure: boxes stay boxes, meshes stay meshes, cylinders, cones and spheres become
// enclosing polyhedra (geometry/enclosing_meshes.hpp). Both the format with object poses and
// subframes (MoveIt 1.1 and ROS 2) and the older one without are read (docs/formats.md).
#include <filesystem>
#include <string>
#include <string_view>

#include "sphereguard/core/types.hpp"
#include "sphereguard/geometry/structure.hpp"

namespace sphereguard {

/// How far outside a curved shape the vertices of its enclosing polyhedron may lie (m).
inline constexpr double kMoveitCurveTolerance = 0.001;

/// The shapes of a .scene text, placed by p_W = X_WS * p_S (X_WS: the scene frame S of the file
/// in W, identity by default; rotation proper). Names: "<object>" for a one-shape object, else
/// "<object>/<k>" (k from 1). InputError "<source>:<line>: ..." on malformed text (a missing
/// number, an unknown shape or marker, a non-positive size, a zero quaternion, a mesh index out
/// of range, no closing "."), on a plane (unbounded: it cannot be covered) and on a file without
/// shapes.
Structure parse_moveit_scene(std::string_view text, const std::string& source,
                             const Pose3& X_WS = Pose3::Identity());

/// Reads and parses a .scene file (parse_moveit_scene); InputError naming the file.
Structure read_moveit_scene(const std::filesystem::path& path,
                            const Pose3& X_WS = Pose3::Identity());

}  // namespace sphereguard
