#pragma once
// Cleaning paths on the structure's surface: waypoints spread by arc length with smooth normals.
#include <string>
#include <vector>

#include "sphereguard/core/types.hpp"
#include "sphereguard/geometry/structure.hpp"

namespace sphereguard {

/// A target given by the user (a targets file or task.targets): a point on the real surface and its
/// outward unit normal (m, W), with an optional name and the name of the segment it belongs to.
struct PathTarget {
  Vec3 position = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  std::string name;     ///< "" for none
  std::string segment;  ///< "" for none; a new name starts a segment, marked on the plots
};

/// A target at p_W with its normal n_W normalised (any length > 0); InputError "<where>: ..." for a
/// non-finite value, a coordinate beyond |x| <= 1e7 m (core/world_range.hpp) or a zero normal.
PathTarget make_path_target(const Vec3& p_W, const Vec3& n_W, const std::string& where);

/// A polyline on the real surface and the outward normal of each of its segments (world frame), or
/// the user's own targets.
struct SurfacePathSpec {
  std::vector<Vec3> corners;          ///< polyline vertices on the surface (m), at least 2
  std::vector<Vec3> segment_normals;  ///< outward unit normal of each segment (corners - 1 of them)
  int waypoints = 88;                 ///< number of waypoints, spread evenly by arc length (>= 2)
  double blend_length = 0.05;         ///< half-width of each corner's turning window (m, >= 0)
  /// The corners' names on the plots' x axis, one per corner ("" for none); empty = A, B, C, ...
  std::vector<std::string> corner_labels;
  /// The user's targets, in path order (at least 2); when given they are the waypoints, and
  /// corners, segment_normals, waypoints, blend_length and corner_labels are not used.
  std::vector<PathTarget> targets;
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
/// With spec.targets the waypoints are the targets, arc length along the straight lines between
/// them (InputError for fewer than 2, non-finite values or non-unit normals).
std::vector<Waypoint> make_surface_path(const SurfacePathSpec& spec);

/// A mark on the plots' x axis: a waypoint number (1-based, fractional between two) and its text.
struct PathMark {
  double waypoint = 1.0;
  std::string label;
};

/// The marks of a path made by make_surface_path(spec): each corner at its arc length
/// (spec.corner_labels, else A, B, ...; 1, 2, ... past 26 corners; "" unmarked), or with targets
/// the first target of each segment labelled with its segment name (none without segment names).
std::vector<PathMark> path_marks(const SurfacePathSpec& spec, const std::vector<Waypoint>& path);

/// InputError unless every corner of `spec` and every waypoint of `path` lies within max_offset (m)
/// of the structure (exact distance to its boxes, meshes and cloud points): the message names the
/// point (task.path.corners[k] or waypoint k, 0- and 1-based as in the scene and the outputs, with
/// the target's name when it has one), its
/// distance and the nearest part. `source` prefixes the message (the scene file).
void require_path_on_structure(const SurfacePathSpec& spec, const std::vector<Waypoint>& path,
                               const Structure& structure, double max_offset,
                               const std::string& source);

/// The A-F path of docs/design.md section 7 on the inner face of the beam whose web is at
/// y = +0.70, in the plane x = 0: down the web, along the bottom flange's top face, around its
/// tip, and along its bottom face to 100 mm past the web.
SurfacePathSpec bridge_cleaning_path();

}  // namespace sphereguard
