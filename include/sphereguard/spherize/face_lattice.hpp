#pragma once
// Sphere-centre lattices on a rectangle, with the triangles that tile it (used to measure
// coverage).
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/spherize/spacing.hpp"

namespace sphereguard {

/// Points in rectangle coordinates (a along u in [0, Lu], b along v in [0, Lv], metres) and a
/// triangulation of the closed rectangle whose vertices are exactly those points.
struct FaceLattice {
  std::vector<Eigen::Vector2d> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// Closed lattice over [0, Lu] x [0, Lv]: corners and boundary included. `spacing` is the in-row
/// spacing (hex rows are sqrt(3)/2 * spacing apart; square rows are spacing apart). Every spacing
/// is rounded down so that the rows and columns fit the rectangle exactly.
FaceLattice make_face_lattice(double length_u, double length_v, Layout layout, double spacing);

/// The closed lattice with the fewest points whose covering radius stays <= max_covering (m): tries
/// every column count and both row directions, each row spacing as large as the radius allows.
FaceLattice fit_face_lattice(double length_u, double length_v, Layout layout, double max_covering);

/// Exact covering radius of a triangle by its own vertices: max over x in the triangle of the
/// distance to the nearest vertex (m).
double triangle_covering_radius(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                const Eigen::Vector2d& c);

}  // namespace sphereguard
