#pragma once
// Triangle-mesh structure for spherizing: adjacency, coplanar regions, their boundary loops and
// rectangle decompositions, and the normal cones at edges and vertices (docs/safety.md, meshes).
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/geometry/triangle_mesh.hpp"

namespace sphereguard::internal {

/// Edge and vertex adjacency of a validated mesh (indices into mesh.vertices / mesh.triangles).
struct MeshTopology {
  std::vector<Vec3> normals;                             ///< unit normal per triangle (W)
  std::vector<std::array<std::uint32_t, 2>> edges;       ///< vertex pairs, first < second
  std::vector<std::array<std::uint32_t, 3>> tri_edges;   ///< edge k of triangle t: (t[k], t[k+1])
  std::vector<std::uint32_t> edge_start, edge_tris;      ///< CSR: triangles of each edge
  std::vector<std::uint32_t> vertex_start, vertex_tris;  ///< CSR: triangles of each vertex

  std::size_t edge_degree(std::size_t e) const { return edge_start[e + 1] - edge_start[e]; }
};

/// Builds the adjacency (sorting, no hashing: O(n log n)).
MeshTopology build_topology(const TriangleMesh& mesh);

/// A normal cone bound: every proximal normal at the feature is within asin(sin_theta) of +axis
/// or -axis. `valid` false: no bound (the feature needs its own centres).
struct NormalCap {
  Vec3 axis = Vec3::UnitZ();
  double sin_theta = 1.0;
  bool valid = false;
};

/// Cap of an edge shared by exactly two triangles: the wedge {n perpendicular to the edge,
/// n . u_i <= 0} with u_i pointing from the edge into triangle i. Invalid for other edges.
NormalCap edge_cap(const TriangleMesh& mesh, const MeshTopology& topo, std::size_t edge);

/// Cap of a vertex around `axis` (unit): with beta the largest elevation of its edge directions
/// above the plane normal to `axis` and gamma the largest angular gap between their projections,
/// tan(theta) = tan(beta) / cos(gamma / 2). Invalid when gamma >= 180 deg.
NormalCap vertex_cap(const TriangleMesh& mesh, const MeshTopology& topo, std::size_t vertex,
                     const Vec3& axis);

/// The straightest pair of edges at a vertex, when two edge directions are within 2.6 deg of
/// opposite: every proximal normal n there has |n . t| <= slack (tan of half the deviation), so a
/// vertex inside a straight edge gets the edge's line bound.
struct VertexLine {
  Vec3 t = Vec3::UnitX();
  double slack = 1.0;
  bool valid = false;
};
VertexLine vertex_line(const TriangleMesh& mesh, const MeshTopology& topo, std::size_t vertex);

/// Area-weighted mean normal of the triangles at a vertex (unit; zero if they cancel).
Vec3 vertex_normal(const TriangleMesh& mesh, const MeshTopology& topo, std::size_t vertex);

/// An axis-aligned rectangle of a region in its plane frame: [a0, a1] x [b0, b1] (m).
struct RegionRect {
  double a0, a1, b0, b1;
};

/// A connected set of coplanar triangles (one planar face of the solid) with its plane frame:
/// p_W = a u + b v + offset normal.
struct MeshRegion {
  std::vector<std::uint32_t> triangles;
  Vec3 normal = Vec3::UnitZ(), u = Vec3::UnitX(), v = Vec3::UnitY();
  double offset = 0.0;
  double area = 0.0;                             ///< m^2
  Eigen::Vector2d lo = Eigen::Vector2d::Zero();  ///< bounds of the region in (a, b) (m)
  Eigen::Vector2d hi = Eigen::Vector2d::Zero();
  std::vector<std::vector<std::uint32_t>> loops;  ///< boundary loops (vertex indices, closed)
  std::vector<RegionRect> rects;                  ///< exact tiling when the region is rectilinear

  Vec3 point(double a, double b) const { return a * u + b * v + offset * normal; }
  Eigen::Vector2d coords(const Vec3& p) const { return {p.dot(u), p.dot(v)}; }
};

/// Coplanarity tolerances of region growing: a triangle joins a region when its normal is within
/// `angle` (rad) of the seed triangle's and its vertices within `offset` (m) of the seed's plane.
struct RegionTolerance {
  double angle = 1e-5;
  double offset = 1e-6;
  double min_extent = 0.0;  ///< regions smaller than this both ways get no loops or tiling (m)
};

/// Coplanar connected regions; region_of[t] gives triangle t's region.
std::vector<MeshRegion> coplanar_regions(const TriangleMesh& mesh, const MeshTopology& topo,
                                         const RegionTolerance& tolerance,
                                         std::vector<std::uint32_t>& region_of);

/// Even-odd point-in-polygon test of (a, b) against the region's loops.
bool region_contains(const TriangleMesh& mesh, const MeshRegion& region, const Eigen::Vector2d& p);

}  // namespace sphereguard::internal
