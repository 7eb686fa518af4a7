#pragma once
// Mesh simplification for the report's view of the virtual surface: quadric-error edge collapses
// (Garland and Heckbert's method), keeping the mesh manifold and its triangles unflipped.
#include <cstddef>

#include "sphereguard/surface/triangle_mesh.hpp"

namespace sphereguard::internal {

/// Collapses the cheapest edges (by the summed plane quadrics of their vertices) until the mesh
/// has at most `max_triangles` triangles or no edge can be collapsed without breaking the link
/// condition, leaving a vertex of degree < 3 or flipping a triangle. Orientation is preserved;
/// unused vertices are dropped. A mesh already small enough is returned as it is.
TriangleMesh decimate_mesh(const TriangleMesh& mesh, std::size_t max_triangles);

}  // namespace sphereguard::internal
