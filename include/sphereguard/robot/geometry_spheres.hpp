#pragma once
// Robot spheres from link collision geometry: the sphere elements of a spherized URDF, spheres
// generated to cover boxes, cylinders and spheres, a sampled check of how well spheres cover the
// geometry, and spheres given on named links. Metres, link frames (link_geometry.hpp).
#include <string>
#include <vector>

#include "sphereguard/robot/link_frames.hpp"
#include "sphereguard/robot/link_geometry.hpp"
#include "sphereguard/robot/robot_spheres.hpp"

namespace sphereguard {

/// A sphere given on a named link (centre in that link's frame A) moved onto the chain link it is
/// fixed to. InputError naming `what` if the link is not on the chain (listing those that are),
/// or the centre or radius is not finite / the radius not > 0.
RobotSphere sphere_on_named_link(const LinkFrames& frames, const std::string& name,
                                 const std::string& link_name, const Vec3& center_A, double radius,
                                 const std::string& what);

/// The sphere elements of a spherized URDF (VAMP's and foam's convention: each link's collision
/// model is a list of <sphere> elements), in file order, named after their element. Other shapes
/// and geometry on links that are not fixed to the chain are skipped with a line in `warnings`.
RobotSpheres collision_sphere_elements(const std::vector<LinkGeometry>& geometry,
                                       std::vector<std::string>& warnings);

/// How generate_geometry_spheres sizes its spheres.
struct GenerateOptions {
  /// Target for how far (m, > 0) a box's spheres may reach beyond the box; cylinders use the same
  /// cells (see the function). Smaller margins need more spheres.
  double margin = 0.02;
  int max_spheres_per_geometry = 5000;  ///< InputError beyond this
};

/// Spheres whose union contains every sphere, box, cylinder and loaded mesh fixed to the chain: a
/// sphere is kept as it is; a box is cut into a grid of equal cells, each inside its circumscribed
/// sphere, the grid chosen so that a cell's sphere reaches at most rho - min(h) <= margin beyond
/// the box (h the cell's half extents, rho = |h|); a cylinder is cut like its bounding box, keeping
/// the cells that meet it; a mesh likewise, keeping the cells within rho of its surface or with
/// their centre inside (winding number), so its spheres may reach up to 2 rho beyond it (the
/// coverage check measures how far). Named "<geometry>_<k>", in geometry order. Geometry on links
/// not fixed to the chain is skipped with a warning; a mesh not loaded (load_link_meshes) is an
/// InputError.
RobotSpheres generate_geometry_spheres(const std::vector<LinkGeometry>& geometry,
                                       const GenerateOptions& options,
                                       std::vector<std::string>& warnings);

/// A sampled coverage check of spheres against the geometry on the same chain links.
struct CoverageReport {
  int samples = 0;                 ///< points sampled in and on the geometry
  int covered = 0;                 ///< of them inside a sphere on the same link
  double fraction = 1.0;           ///< covered / samples
  double worst_uncovered = 0.0;    ///< largest distance from an uncovered point to a sphere (m)
  double max_reach = 0.0;          ///< largest distance from a sampled sphere surface point to its
                                   ///< link's geometry (m): how far the spheres bulge out
  std::vector<std::string> lines;  ///< one summary line per geometry, for reports
};

/// Samples `samples_per_geometry` points per primitive fixed to the chain (half inside, half on
/// the surface) and checks each against the spheres of its link; samples the spheres' surfaces to
/// measure how far they reach beyond their link's geometry. Meshes not loaded and unattached
/// geometry are not sampled. Deterministic for a given seed.
CoverageReport check_geometry_coverage(const RobotSpheres& spheres,
                                       const std::vector<LinkGeometry>& geometry,
                                       int samples_per_geometry = 2000, unsigned seed = 1);

}  // namespace sphereguard
