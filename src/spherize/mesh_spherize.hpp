#pragma once
// Environment spheres on triangle meshes and their certificate entries (docs/safety.md, "Meshes").
#include <functional>
#include <string>
#include <vector>

#include "sphereguard/geometry/structure.hpp"
#include "sphereguard/spheres/sphere_set.hpp"
#include "sphereguard/spherize/certificate.hpp"
#include "spherize/centre_merger.hpp"
#include "spherize/lattice_placement.hpp"
#include "spherize/mesh_regions.hpp"

namespace sphereguard::internal {

/// What the mesh path aims for; R and r come from the certificate.
struct MeshSpherizeParams {
  LatticeChoice lattice;          ///< how rectangular faces are covered (as for boxes)
  double face_spacing = 0.0;      ///< in-row spacing of lattices on other planar faces (m)
  double face_covering = 0.0;     ///< covering radius the layout is meant to reach (m)
  double target_clearance = 0.0;  ///< every mesh feature is refined until it proves this (m;
                                  ///< the face covering's less the centres' float rounding)
  RegionTolerance tolerance;      ///< coplanarity of triangles merged into one face
  std::function<void(const std::string&)> progress;  ///< one line per stage (may be empty)
};

/// Covers every mesh: rectilinear faces with the box path's lattices, other large planar faces
/// with a clipped lattice and boundary points, curved or small-faceted parts with a Poisson-disk
/// sample of the surface; then measures every triangle, edge and vertex against all centres in
/// `spheres` (boxes' included) and adds centres where a feature falls below the target. Appends
/// the entries to `cert` (faces per planar face, the rest aggregated per mesh). InputError for an
/// invalid mesh.
void spherize_meshes(const std::vector<MeshSolid>& meshes, const MeshSpherizeParams& params,
                     CentreMerger& merger, SphereSet& spheres, SafetyCertificate& cert);

}  // namespace sphereguard::internal
