#pragma once
// The FCL peer of `sphereguard bench` (issue 4): the same structure and robot in FCL 0.7, queried
// the way an FCL user would. Only fcl_peer.cpp includes FCL, and it is compiled without AVX so that
// Eigen's alignment matches Debian's libfcl (peer/CMakeLists.txt). This interface therefore uses
// only Vec3 and Mat3, whose layout does not depend on the vector ISA (no Isometry3d, no Matrix4d).
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "sphereguard/core/types.hpp"
#include "sphereguard/geometry/structure.hpp"
#include "sphereguard/spheres/sphere_set.hpp"

namespace sphereguard::peer {

/// FCL's version string ("0.7.0").
const char* fcl_version();

/// A triangle mesh in W (m): vertices and index triples wound counter-clockwise seen from outside.
struct TriangleSoup {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// Every box of the structure as 8 corners and 12 outward triangles (boxes are not merged: faces
/// inside the union stay, which does not change distances from points outside the solid).
TriangleSoup structure_triangles(const Structure& structure);

/// A rigid pose without Eigen's 4x4 types: p_W = rotation * p_C + translation (m).
struct RigidPose {
  Mat3 rotation = Mat3::Identity();
  Vec3 translation = Vec3::Zero();
};

/// An fcl::Capsuled: the points within `radius` of a segment of `length` along the local z axis,
/// centred on the origin of its frame C (m).
struct CapsuleShape {
  double radius = 0.0;
  double length = 0.0;
};

/// Methods (b) and (d): the structure as one fcl::BVHModel<fcl::OBBRSSd> (PQP's method), queried
/// with fcl::distance and fcl::collide by FCL spheres and capsules. FCL 0.7 gives no meaningful
/// distance for a body that intersects a triangle (ShapeMeshDistanceTraversalNode::leafTesting
/// keeps an uninitialised value when the narrow phase reports contact), so a distance counts only
/// for a body that does not collide: sphere_collides / capsule_collides tell. Not thread-safe.
class FclMeshPeer {
 public:
  /// sphere_radii: the robot spheres (m, > 0); capsules: the link capsules (m, > 0).
  FclMeshPeer(const Structure& structure, std::span<const double> sphere_radii,
              std::span<const CapsuleShape> capsules);
  ~FclMeshPeer();
  FclMeshPeer(const FclMeshPeer&) = delete;
  FclMeshPeer& operator=(const FclMeshPeer&) = delete;

  std::size_t triangle_count() const noexcept;

  /// (b): poses the spheres at p_W (one per radius), writes each sphere's exact distance to the
  /// mesh into `distances` (fcl::distance, default request: no nearest points, exact), then runs
  /// fcl::collide sphere by sphere until the first contact. Returns the collision verdict.
  bool query_spheres(std::span<const Vec3> p_W, std::span<double> distances);

  /// (d): the same with the capsules posed by X_WC (one per capsule).
  bool query_capsules(std::span<const RigidPose> X_WC, std::span<double> distances);

  /// Whether sphere (capsule) i, at its pose of the last query, touches the mesh on its own.
  bool sphere_collides(std::size_t i);
  bool capsule_collides(std::size_t i);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Method (c): one fcl::Sphered object per environment sphere (one shared geometry) in an
/// fcl::DynamicAABBTreeCollisionManagerd, queried per robot sphere with FCL's default broadphase
/// distance and collision callbacks. Not thread-safe (one per thread).
class FclSpherePeer {
 public:
  /// Registers every sphere of `environment` (float centres taken as they are) and builds the tree.
  FclSpherePeer(const SphereSet& environment, std::span<const double> sphere_radii);
  ~FclSpherePeer();
  FclSpherePeer(const FclSpherePeer&) = delete;
  FclSpherePeer& operator=(const FclSpherePeer&) = delete;

  std::size_t size() const noexcept;

  /// Poses the robot spheres at p_W, writes each one's clearance to its nearest environment
  /// sphere into `distances` (manager distance; FCL reports -1 for overlapping spheres), then runs
  /// the manager's collide per sphere until the first contact. Returns the collision verdict.
  bool query_spheres(std::span<const Vec3> p_W, std::span<double> distances);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sphereguard::peer
