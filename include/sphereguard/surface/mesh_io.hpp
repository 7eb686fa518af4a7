#pragma once
// Mesh files: binary little-endian PLY or ASCII Wavefront OBJ, chosen by the file extension.
#include <filesystem>
#include <string>

#include "sphereguard/geometry/triangle_mesh.hpp"

namespace sphereguard {

/// Mesh file formats that write_mesh knows.
enum class MeshFormat { kPly, kObj };

/// The format for `path` by its extension (.ply or .obj, any case); InputError naming the path
/// and the expected extensions otherwise.
MeshFormat mesh_format_for(const std::filesystem::path& path);

/// Binary little-endian PLY: float x, y, z vertices (m) and uchar-count / int-index faces.
/// InputError if the mesh has more than 2^31 - 1 vertices.
std::string mesh_to_ply(const TriangleMesh& mesh);

/// ASCII OBJ: `v x y z` lines (m, the shortest decimals that round-trip the float value, the
/// precision PLY stores) and 1-based `f a b c` lines.
std::string mesh_to_obj(const TriangleMesh& mesh);

/// Writes the mesh atomically in the format of its extension (see mesh_format_for).
void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace sphereguard
