#pragma once
// Environment spheres for polyhedral structures: hex or square lattices on the exposed faces of
// boxes and on the faces of triangle meshes.
#include <functional>
#include <string>

#include "sphereguard/geometry/structure.hpp"
#include "sphereguard/spheres/sphere_set.hpp"
#include "sphereguard/spherize/certificate.hpp"
#include "sphereguard/spherize/cloud_spherize.hpp"
#include "sphereguard/spherize/spacing.hpp"

namespace sphereguard {

/// Default limit on the sphere count estimated before spherizing (size_estimate.cpp): 5e7 spheres
/// are about 1 GB of set and index; more is almost always a unit mistake.
inline constexpr double kDefaultMaxSpheres = 5e7;

/// Spherize parameters; the defaults are the paper's R, r and Ds.
struct SpherizeOptions {
  double env_radius = 0.02;     ///< R, environment sphere radius (m)
  double robot_radius = 0.044;  ///< r, the smallest robot sphere radius (m)
  double safety = 0.006;        ///< Ds, clearance to prove (m)
  Layout layout = Layout::kHex;
  double spacing =
      0.0;  ///< face in-row spacing (m); 0 = the layout's largest safe spacing less margin
  double margin = 1e-3;  ///< relative reduction of the default spacing that absorbs float rounding
  /// Refuse (InputError) when the sphere count estimated from the surface exceeds this.
  double max_spheres = kDefaultMaxSpheres;
  /// Called with one line per stage of the mesh certificate (placement, each refinement round,
  /// the final measure), from the calling thread; empty: silent.
  std::function<void(const std::string&)> progress;
};

/// The sphere set and the certificate measured on it.
struct SpherizeResult {
  SphereSet spheres;
  SafetyCertificate certificate;
  std::vector<ScanAdditions> scan_additions;  ///< per cloud, when the structure has CAD boxes
};

/// Refuses (InputError) a structure that is empty, breaks the coordinate rule
/// (core/world_range.hpp) or whose sphere count, estimated from its surface at the options'
/// spacing, exceeds options.max_spheres (the message gives the estimate and the likely unit
/// mistake). spherize calls it before any geometry; callers call it to name the scene in the
/// message.
void check_structure_size(const Structure& structure, const SpherizeOptions& options);

/// Covers every exposed face of the structure with a closed lattice (corners and edges included),
/// merges centres shared by neighbouring faces, covers every mesh (coplanar triangles merged into
/// faces; docs/safety.md, "Meshes"), and measures one certificate on the float centres.
/// InputError for bad parameters; the result may be unsafe (certificate.safe == false).
/// Scanned clouds (structure.clouds) add their own spheres and are merged with the boxes (the CAD):
/// every sphere then has radius R + 3 sigma (the largest cloud noise), the CAD part is spaced to
/// absorb the scan's offset from the CAD, and points off the CAD are the scan_additions
/// (docs/safety.md section 8).
SpherizeResult spherize(const Structure& structure, const SpherizeOptions& options);

}  // namespace sphereguard
