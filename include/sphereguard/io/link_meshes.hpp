#pragma once
// Mesh files named by a URDF's <collision><geometry><mesh filename=...>: where they are, and
// loading them into the links' collision geometry (docs/robot.md, "Meshes on links").
#include <filesystem>
#include <string>
#include <vector>

#include "sphereguard/robot/link_geometry.hpp"

namespace sphereguard {

/// The file a URDF mesh reference names: "package://PKG/REST" is looked up as DIR/PKG/REST for
/// each DIR of the environment variable ROS_PACKAGE_PATH, then in the URDF's directory and its
/// ancestors (a directory named PKG, or one holding PKG); "file:///ABS" is ABS; any other text is
/// a path relative to the URDF's directory. InputError naming `what` and every place tried when
/// no regular file is found, or for another URI scheme.
std::filesystem::path resolve_mesh_uri(const std::string& uri,
                                       const std::filesystem::path& urdf_file,
                                       const std::string& what);

/// Reads (read_mesh_file) and scales by mesh_scale every mesh of `geometry` that is fixed to the
/// chain and not loaded yet; the mesh's vertices are in the geometry frame G (m). InputError
/// naming the collision element, its line and the file for a missing or bad mesh.
void load_link_meshes(std::vector<LinkGeometry>& geometry, const std::filesystem::path& urdf_file);

}  // namespace sphereguard
