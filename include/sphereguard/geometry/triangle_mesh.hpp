#pragma once
// Indexed triangle meshes: structure surfaces read from mesh files and the exported virtual
// surface.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sphereguard/core/types.hpp"

namespace sphereguard {

/// A triangle the mesh reader dropped for zero area as read (repeated or collinear vertices).
struct CollapsedTriangle {
  std::array<std::uint32_t, 3> t{};  ///< indices into the mesh's vertices
  std::size_t face = 0;              ///< 1-based among the file's faces
};

/// An indexed triangle mesh in the world frame (m); every triangle is counter-clockwise seen
/// from outside, so its right-hand normal points outward.
struct TriangleMesh {
  std::vector<Vec3> vertices;  ///< vertex positions p_WV (m, world frame)
  std::vector<std::array<std::uint32_t, 3>>
      triangles;  ///< indices into `vertices`, CCW from outside
  /// Bound (m, W) on how far each vertex may lie from the file's own value: the mesh reader keeps
  /// coordinates as float (0 for binary STL, whose file values are floats already); the
  /// certificate lowers the mesh's clearances by it.
  double file_rounding = 0.0;
  /// The file's triangles of zero area as read: not surface, but their lines must lie on the
  /// surface that is certified (require_collapsed_covered).
  std::vector<CollapsedTriangle> collapsed;

  bool empty() const noexcept { return triangles.empty(); }
};

/// InputError "<where>: triangle N has no area as read ..." for a collapsed triangle that spans
/// more than 2 file_rounding and whose line is neither an edge of the mesh's triangles nor two of
/// them meeting at its middle vertex: every point of the file's triangle must lie on (or within the
/// rounding of) the surface the certificate covers (docs/safety.md, "The file's surface").
void require_collapsed_covered(const TriangleMesh& mesh, const std::string& where);

/// Sum of the triangle areas (m^2).
double mesh_area(const TriangleMesh& mesh);

/// Enclosed volume by the divergence theorem (m^3): exact for a closed mesh, positive when the
/// triangles face outward; meaningless for an open mesh.
double mesh_volume(const TriangleMesh& mesh);

/// Axis-aligned bounds of the vertices: {min, max} (m); zero box when there are none.
std::pair<Vec3, Vec3> mesh_bounds(const TriangleMesh& mesh);

/// Throws InputError (prefixed by `where`) unless the mesh has at least one triangle, finite
/// vertices, indices in range and no triangle of zero area (a repeated or collinear vertex).
void validate_mesh(const TriangleMesh& mesh, const std::string& where);

/// Throws InputError (prefixed by `where`) unless every vertex (m, W: after scale and placement)
/// keeps the coordinate rule of core/world_range.hpp: within +-1e7 m, the mesh at most 10 km
/// across.
void require_world_mesh(const TriangleMesh& mesh, const std::string& where);

/// Applies p_W = rotation * (scale * p_M) + translation to every vertex (m; scale > 0). A negative
/// determinant is not allowed, so the triangles keep their orientation.
void transform_mesh(TriangleMesh& mesh, const Mat3& rotation, const Vec3& translation,
                    double scale);

}  // namespace sphereguard
