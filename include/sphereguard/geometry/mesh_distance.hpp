#pragma once
// Exact point distances to a triangle mesh (a bounding-box tree over its triangles) and the
// generalized winding number for inside tests. One frame for mesh and points; metres.
#include <cstdint>
#include <limits>
#include <vector>

#include "sphereguard/core/types.hpp"
#include "sphereguard/geometry/triangle_mesh.hpp"

namespace sphereguard {

/// The point of the closed triangle abc nearest to p (m).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// A triangle mesh prepared for many point queries: distance to its surface, inside tests and
/// uniform surface samples. Holds its own copy of the mesh.
class MeshDistance {
 public:
  /// InputError (prefixed by `where`) if validate_mesh rejects the mesh.
  explicit MeshDistance(TriangleMesh mesh, const std::string& where = "mesh");

  /// Distance (m) from p to the nearest point of any triangle, or `upper` when that distance is
  /// at least `upper` (the search stops early then).
  double distance(const Vec3& p, double upper = std::numeric_limits<double>::infinity()) const;

  /// The generalized winding number about p (sum of the triangles' signed solid angles / 4 pi):
  /// 1 inside and 0 outside a closed mesh whose triangles face outward; fractional for open ones.
  double winding_number(const Vec3& p) const;

  /// winding_number(p) > 0.5: inside the solid the mesh bounds.
  bool contains(const Vec3& p) const { return winding_number(p) > 0.5; }

  /// A uniform random point of the surface (triangles chosen by area), from u1, u2, u3 in [0, 1).
  Vec3 surface_point(double u1, double u2, double u3) const;

  const TriangleMesh& mesh() const noexcept { return mesh_; }
  const Vec3& lower() const noexcept { return lower_; }  ///< bounds of the vertices (m)
  const Vec3& upper() const noexcept { return upper_; }

 private:
  struct Node {
    Vec3 lo, hi;              // bounds of the node's triangles
    std::uint32_t first = 0;  // leaf: first index into order_; inner: left child
    std::uint32_t count = 0;  // leaf: number of triangles; inner: 0
    std::uint32_t right = 0;  // inner: right child
  };
  std::uint32_t build(std::uint32_t first, std::uint32_t count, std::vector<Vec3>& centroids);

  TriangleMesh mesh_;
  Vec3 lower_ = Vec3::Zero(), upper_ = Vec3::Zero();
  std::vector<std::uint32_t> order_;  // triangle ids, grouped by leaf
  std::vector<Node> nodes_;           // nodes_[0] is the root
  std::vector<double> area_prefix_;   // cumulative triangle areas, for surface_point
};

}  // namespace sphereguard
