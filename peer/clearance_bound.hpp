#pragma once
// How far a sphere-set clearance may differ from the exact clearance to the real surface
// (docs/benchmarks.md, "What the answers must agree on"). Metres.
//
// A robot sphere of radius r has its centre p outside the solid at exact distance h = D + r from
// it (D: exact clearance, FCL's mesh distance). Environment spheres of radius R have their centres
// e_j on the real surface, and every surface point lies within the covering radius rho of some
// centre of its own face or edge (the certificate's measured maxima). The sphere-set clearance is
// d_s = min_j |p - e_j| - r - R. Then
//   lower: every e_j is a point of the solid, so |p - e_j| >= h and d_s >= D - R;
//   upper: the nearest solid point q has p - q perpendicular to the face (or edge line) holding q,
//          and some centre e of that face (edge) lies in its plane (on its line) within rho of q,
//          so |p - e|^2 = h^2 + |q - e|^2 <= h^2 + rho^2 and d_s <= sqrt(h^2 + rho^2) - r - R
//          (at a vertex, e is on the vertex itself, up to the vertex offset in the tolerance).
// The upper slack sqrt(h^2 + rho^2) - h is below rho^2 / (2 h): largest for the smallest sphere
// close to the surface (h = r = 0.044, rho = 0.040: 14.6 mm), under 2.7 mm at h = 0.3 m.
// `tolerance` absorbs the centres' distance from their faces (certificate off_surface) and float
// rounding of the single-precision centres.
#include <algorithm>
#include <cmath>

#include "sphereguard/spherize/certificate.hpp"

namespace sphereguard::peer {

/// Interval that must hold the sphere-set clearance d_s of a robot sphere (m).
struct ClearanceInterval {
  double lower = 0.0;
  double upper = 0.0;
  bool contains(double d_s) const { return d_s >= lower && d_s <= upper; }
};

/// [D - R - tol, sqrt((D + r)^2 + rho^2) - r - R + tol] for exact clearance D >= 0 (m).
inline ClearanceInterval sphere_clearance_interval(double exact_clearance, double robot_radius,
                                                   double env_radius, double covering_radius,
                                                   double tolerance) {
  const double h = exact_clearance + robot_radius;
  return {
      exact_clearance - env_radius - tolerance,
      std::sqrt(h * h + covering_radius * covering_radius) - robot_radius - env_radius + tolerance};
}

/// rho of the bound: the largest face or edge covering radius measured (m).
inline double certificate_covering_radius(const SafetyCertificate& c) {
  return std::max(c.max_face_covering_radius, c.max_edge_covering_radius);
}

/// Tolerance of the bound: the largest distance of a centre from its face, line or vertex, plus
/// 1e-5 m for float centres and single-precision clearances.
inline double certificate_tolerance(const SafetyCertificate& c) {
  double off = c.max_vertex_offset;
  for (const auto* list : {&c.faces, &c.edges, &c.vertices}) {
    for (const FeatureCoverage& f : *list) off = std::max(off, f.off_surface);
  }
  return off + 1e-5;
}

}  // namespace sphereguard::peer
