#pragma once
// A light version of the virtual-surface mesh for the report's view. Every vertex of the virtual
// surface lies on one environment sphere (the nearest), so vertices are clustered per sphere by
// direction (cube-map cells on that sphere), never across spheres or across a thin shell.
#include "sphereguard/geometry/triangle_mesh.hpp"
#include "sphereguard/spheres/sphere_index.hpp"

namespace sphereguard::internal {

/// Merges the vertices of `mesh` that share their nearest sphere of `environment` and a cube-map
/// cell of their direction from its centre (6 cells_per_edge^2 cells a sphere); each merged vertex
/// is the cluster mean pushed back onto its sphere. Collapsed and repeated triangles are dropped;
/// orientation is kept. cells_per_edge >= 1; InputError otherwise.
TriangleMesh cluster_on_spheres(const TriangleMesh& mesh, const SphereIndex& environment,
                                int cells_per_edge);

}  // namespace sphereguard::internal
