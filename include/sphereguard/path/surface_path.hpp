#pragma once
// Cleaning paths on the structure's surface: waypoints spread by arc length with smooth normals.
#include <string>
#include <vector>

#include "sphereguard/core/types.hpp"
#include "sphereguard/geometry/structure.hpp"

namespace sphereguard {

/// A polyline on the real surface and the outward normal of each of its segments (world frame).
struct SurfacePathSpec {
  std::vector<Vec3> corners;          ///< polyline vertices on the surface (m), at least 2
  std::vector<Vec3> segment_normals;  ///< outward unit normal of each segment (corners - 1 of them)
  int waypoints = 88;                 ///< number of waypoints, spread evenly by arc length (>= 2)
  double blend_length = 0.05;         ///< half-width of each corner's turning window (m, >= 0)
  /// The corners' names on the plots' x axis, one per corner ("" for none); empty = A, B, C, ...
  std::vector<std::string> corner_labels;
};

/// A target on the surface: position and blended outward unit normal (W), arc length from start.
struct Waypoint {
  Vec3 position = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  double arc_length = 0.0;  ///< m
};

/// Waypoints at equal arc-length steps (first and last corners included). At each corner the normal
/// turns from one segment's normal to the next about their common axis, by a smooth-step fraction
/// over +-blend_length of arc; overlapping corners (the 20 mm flange tip) add their turns.
/// InputError on bad specs (sizes, non-unit normals, zero-length segments, opposite normals).
std::vector<Waypoint> make_surface_path(const SurfacePathSpec& spec);

/// InputError unless every corner of `spec` and every waypoint of `path` lies within max_offset (m)
/// of the structure (exact distance to its boxes, meshes and cloud points): the message names the
/// point (task.path.corners[k] or waypoint k, 0- and 1-based as in the scene and the outputs), its
/// distance and the nearest part. `source` prefixes the message (the scene file).
void require_path_on_structure(const SurfacePathSpec& spec, const std::vector<Waypoint>& path,
                               const Structure& structure, double max_offset,
                               const std::string& source);

/// The A-F path of docs/design.md section 7 on the inner face of the beam whose web is at
/// y = +0.70, in the plane x = 0: down the web, along the bottom flange's top face, around its
/// tip, and along its bottom face to 100 mm past the web.
SurfacePathSpec bridge_cleaning_path();

}  // namespace sphereguard
