#include "sphereguard/path/surface_path.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "sphereguard/core/error.hpp"
#include "sphereguard/core/world_range.hpp"

namespace sphereguard {

namespace {

void validate(const SurfacePathSpec& spec) {
  if (spec.corners.size() < 2) throw InputError("path: expected at least 2 corners");
  if (spec.segment_normals.size() + 1 != spec.corners.size()) {
    throw InputError("path: expected " + std::to_string(spec.corners.size() - 1) +
                     " segment normals (one per segment), got " +
                     std::to_string(spec.segment_normals.size()));
  }
  if (spec.waypoints < 2) throw InputError("path waypoints: expected at least 2");
  require_finite(spec.blend_length, "path blend_length");
  if (spec.blend_length < 0.0) throw InputError("path blend_length: expected >= 0");
  for (std::size_t i = 0; i < spec.corners.size(); ++i) {
    if (!spec.corners[i].allFinite())
      throw InputError("path corner " + std::to_string(i) + ": not finite");
  }
  for (std::size_t i = 0; i + 1 < spec.corners.size(); ++i) {
    const Vec3& n = spec.segment_normals[i];
    if (!n.allFinite() || std::abs(n.norm() - 1.0) > 1e-6) {
      throw InputError("path segment normal " + std::to_string(i) + ": expected a unit vector");
    }
    if ((spec.corners[i + 1] - spec.corners[i]).norm() <= 0.0) {
      throw InputError("path segment " + std::to_string(i) + ": zero length");
    }
  }
}

// The targets as waypoints, arc length along the straight lines between them.
std::vector<Waypoint> target_waypoints(const std::vector<PathTarget>& targets) {
  if (targets.size() < 2) throw InputError("path targets: expected at least 2 targets");
  std::vector<Waypoint> out;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const PathTarget& t = targets[i];
    if (!t.position.allFinite()) {
      throw InputError("path target " + std::to_string(i) + ": position not finite");
    }
    if (!t.normal.allFinite() || std::abs(t.normal.norm() - 1.0) > 1e-6) {
      throw InputError("path target " + std::to_string(i) + ": expected a unit normal");
    }
    const double s =
        out.empty() ? 0.0 : out.back().arc_length + (t.position - out.back().position).norm();
    out.push_back({t.position, t.normal, s});
  }
  return out;
}

// "A", "B", ... for corner k of n (1, 2, ... past 26 corners) unless `labels` names it.
std::string corner_label(std::size_t k, std::size_t n, const std::vector<std::string>& labels) {
  if (k < labels.size()) return labels[k];
  return n <= 26 ? std::string(1, static_cast<char>('A' + k)) : std::to_string(k + 1);
}

// Smooth step from 0 (t <= -b) to 1 (t >= b), C1: the fraction of a corner's turn done at t.
double smooth_fraction(double t, double b) {
  const double x = std::clamp(0.5 + 0.5 * t / b, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

}  // namespace

PathTarget make_path_target(const Vec3& p_W, const Vec3& n_W, const std::string& where) {
  require_world_point(p_W, where + ": position");
  if (!n_W.allFinite()) throw InputError(where + ": normal: expected finite numbers");
  const double length = n_W.stableNorm();  // no overflow: (0, 1e300, 0) is a normal too
  if (!(length > 1e-12)) {
    throw InputError(where +
                     ": normal (nx, ny, nz) is zero: expected the surface's outward normal "
                     "(any length > 0, it is normalised)");
  }
  return {p_W, n_W / length, "", ""};
}

std::vector<Waypoint> make_surface_path(const SurfacePathSpec& spec) {
  if (!spec.targets.empty()) return target_waypoints(spec.targets);
  validate(spec);
  const std::size_t segments = spec.segment_normals.size();
  std::vector<double> start(segments + 1, 0.0);  // arc length at each corner
  for (std::size_t i = 0; i < segments; ++i) {
    start[i + 1] = start[i] + (spec.corners[i + 1] - spec.corners[i]).norm();
  }
  // Each corner k turns the normal from segment k-1's to segment k's about their common axis.
  struct Turn {
    Vec3 axis;
    double angle;
  };
  std::vector<Turn> turns(segments, Turn{Vec3::UnitX(), 0.0});
  for (std::size_t k = 1; k < segments; ++k) {
    const Vec3& a = spec.segment_normals[k - 1];
    const Vec3& b = spec.segment_normals[k];
    const Vec3 axis = a.cross(b);
    const double angle = std::atan2(axis.norm(), a.dot(b));
    if (angle < 1e-12) continue;
    if (axis.norm() < 1e-9) {
      throw InputError("path: segments " + std::to_string(k - 1) + " and " + std::to_string(k) +
                       " have opposite normals; add a segment between them");
    }
    turns[k] = {axis.normalized(), angle};
  }
  const double total = start.back();
  std::vector<Waypoint> out(static_cast<std::size_t>(spec.waypoints));
  std::size_t segment = 0;
  for (int w = 0; w < spec.waypoints; ++w) {
    const double s = total * w / (spec.waypoints - 1);
    while (segment + 1 < segments && s > start[segment + 1]) ++segment;
    const double t = (s - start[segment]) / (start[segment + 1] - start[segment]);
    Waypoint& wp = out[static_cast<std::size_t>(w)];
    wp.arc_length = s;
    wp.position = spec.corners[segment] + t * (spec.corners[segment + 1] - spec.corners[segment]);
    if (spec.blend_length == 0.0) {
      wp.normal = spec.segment_normals[segment];
      continue;
    }
    // Apply every corner's turn by the fraction of it done at s, in path order.
    Vec3 n = spec.segment_normals[0];
    for (std::size_t k = 1; k < segments; ++k) {
      if (turns[k].angle == 0.0) continue;
      const double fraction = smooth_fraction(s - start[k], spec.blend_length);
      n = Eigen::AngleAxisd(fraction * turns[k].angle, turns[k].axis) * n;
    }
    wp.normal = n.normalized();
  }
  return out;
}

std::vector<PathMark> path_marks(const SurfacePathSpec& spec, const std::vector<Waypoint>& path) {
  std::vector<PathMark> marks;
  if (!spec.targets.empty()) {
    for (std::size_t i = 0; i < spec.targets.size(); ++i) {
      const std::string& segment = spec.targets[i].segment;
      if (!segment.empty() && (i == 0 || segment != spec.targets[i - 1].segment)) {
        marks.push_back({static_cast<double>(i + 1), segment});
      }
    }
    return marks;
  }
  const std::vector<Vec3>& corners = spec.corners;
  if (path.size() < 2 || corners.size() < 2) return marks;
  double s = 0.0;
  for (std::size_t k = 0; k < corners.size(); ++k) {
    if (k > 0) s += (corners[k] - corners[k - 1]).norm();
    std::size_t i = 1;  // path[i - 1].arc_length <= s <= path[i].arc_length, clamped to the ends
    while (i + 1 < path.size() && path[i].arc_length < s) ++i;
    const double a = path[i - 1].arc_length, b = path[i].arc_length;
    const double t = b > a ? std::clamp((s - a) / (b - a), 0.0, 1.0) : 0.0;
    const std::string label = corner_label(k, corners.size(), spec.corner_labels);
    if (!label.empty()) marks.push_back({static_cast<double>(i) + t, label});
  }
  return marks;
}

void require_path_on_structure(const SurfacePathSpec& spec, const std::vector<Waypoint>& path,
                               const Structure& structure, double max_offset,
                               const std::string& source) {
  std::vector<Vec3> points = spec.corners;
  for (const Waypoint& w : path) points.push_back(w.position);
  const std::vector<StructurePart> nearest = nearest_structure_parts(structure, points);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (nearest[i].distance <= max_offset) continue;
    const bool corner = i < spec.corners.size();
    const std::size_t w = i - spec.corners.size();  // 0-based waypoint, when not a corner
    std::string what = corner ? "task.path.corners[" + std::to_string(i) + "]"
                              : "waypoint " + std::to_string(w + 1);
    if (!corner && w < spec.targets.size() && !spec.targets[w].name.empty()) {
      what += " (target '" + spec.targets[w].name + "')";
    }
    char text[400];
    std::snprintf(text, sizeof text,
                  "%s: %s at (%.3f, %.3f, %.3f) is %.3f m from the structure (nearest part "
                  "'%s'): path points must lie within task.max_path_offset = %.3f m of a surface",
                  source.c_str(), what.c_str(), points[i].x(), points[i].y(), points[i].z(),
                  nearest[i].distance, nearest[i].name.c_str(), max_offset);
    throw InputError(text);
  }
}

SurfacePathSpec bridge_cleaning_path() {
  // Beam web centre plane y = 0.70, web 0.012 thick: the inner (bay-side) web face is y = 0.694.
  // Bottom flange: z in [0.50, 0.52], y in [0.55, 0.85]; top flange bottom face z = 1.08.
  const double y_web = 0.694, y_tip = 0.55, z_top = 1.08, z_flange_top = 0.52, z_bottom = 0.50;
  SurfacePathSpec spec;
  spec.corners = {
      Vec3(0.0, y_web, z_top - 0.02),         // A: web, 20 mm below the top flange
      Vec3(0.0, y_web, z_flange_top + 0.02),  // B: web, 20 mm above the bottom flange
      Vec3(0.0, y_web, z_flange_top),         // web / flange junction (concave)
      Vec3(0.0, y_tip, z_flange_top),         // C: tip of the flange's top face
      Vec3(0.0, y_tip, z_bottom),             // D: bottom face at the tip
      Vec3(0.0, 0.70, z_bottom),              // E: under the web
      Vec3(0.0, 0.80, z_bottom),              // F: 100 mm past the web
  };
  spec.segment_normals = {-Vec3::UnitY(), -Vec3::UnitY(), Vec3::UnitZ(),
                          -Vec3::UnitY(), -Vec3::UnitZ(), -Vec3::UnitZ()};
  spec.corner_labels = {"A", "B", "", "C", "D", "E", "F"};  // the paper's names
  return spec;
}

}  // namespace sphereguard
