#pragma once
// Reading structure meshes: STL (binary and ASCII), Wavefront OBJ and PLY, parsed with assimp.
#include <filesystem>
#include <string>
#include <string_view>

#include "sphereguard/geometry/triangle_mesh.hpp"

namespace sphereguard {

/// Mesh file formats that read_mesh_file knows.
enum class MeshFileFormat { kStl, kObj, kPly };

/// The format for `path` by its extension (.stl, .obj or .ply, any case); InputError naming the
/// path and the expected extensions otherwise.
MeshFileFormat mesh_file_format_for(const std::filesystem::path& path);

/// Parses mesh bytes of the given format. The result has welded vertices (identical positions
/// share one index), triangles only (polygons are triangulated, points and lines ignored) and no
/// zero-area triangles; the coordinates are taken as metres in the file's own frame. InputError
/// whose message starts with `source` on truncated or malformed data (assimp's message included),
/// non-finite coordinates, an impossible element count or a mesh with no triangle left.
TriangleMesh parse_mesh(std::string_view bytes, MeshFileFormat format, const std::string& source);

/// Reads and parses a mesh file (format by extension, see parse_mesh); InputError naming the file.
TriangleMesh read_mesh_file(const std::filesystem::path& path);

}  // namespace sphereguard
