#pragma once
// Collision geometry fixed to a chain link (from a URDF's <collision> elements): spheres, boxes,
// cylinders and meshes, with exact point distances and uniform samples for coverage checks.
#include <memory>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "sphereguard/core/types.hpp"
#include "sphereguard/geometry/mesh_distance.hpp"

namespace sphereguard {

/// One solid shape on a link. Metres; the shape is centred on its frame G (a cylinder along G's z).
struct LinkGeometry {
  enum class Shape { kSphere, kBox, kCylinder, kMesh };
  std::string name;       ///< e.g. the URDF collision name, or "<link>_<i>"
  std::string link_name;  ///< the named link it belongs to
  /// The chain link it is rigidly fixed to (0 = base .. n = tip), or -1 when its link is not fixed
  /// to the chain (then X_LG is in its own link's frame).
  int link = -1;
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  ///< geometry frame G in link frame L
  Shape shape = Shape::kSphere;
  double radius = 0.0;             ///< sphere and cylinder radius (m)
  double length = 0.0;             ///< cylinder length along G's z (m)
  Vec3 size = Vec3::Zero();        ///< box edge lengths along G's x, y, z (m)
  std::string mesh_filename;       ///< mesh file as written in the source (may be package://...)
  Vec3 mesh_scale = Vec3::Ones();  ///< mesh scale per axis
  /// The mesh's triangles in G (scaled), once loaded (load_link_meshes); null before.
  std::shared_ptr<const MeshDistance> mesh;
  int line = 0;  ///< line of its element in the source file (0 = unknown)
};

/// "sphere", "box", "cylinder" or "mesh".
const char* shape_name(LinkGeometry::Shape shape);

/// Distance (m) from p_L (in the link frame L) to the solid: 0 inside (a mesh's inside by its
/// winding number). InputError for a mesh that is not loaded.
double distance_to_geometry(const LinkGeometry& g, const Vec3& p_L);

/// A uniform random point of the solid (on_surface = false) or of its boundary (true), in L. A
/// mesh's inside is sampled by rejection in its bounds (its surface when that finds no inside
/// point, as for an open mesh). InputError for a mesh that is not loaded.
Vec3 sample_geometry(const LinkGeometry& g, bool on_surface, std::mt19937& rng);

}  // namespace sphereguard
