#pragma once
// Closed polyhedra that contain a curved primitive (cylinder, cone, sphere) and stay within a
// tolerance of it, so that covering the polyhedron's surface keeps the clearance promise for the
// real shape (docs/formats.md, "MoveIt scene files"). All in the shape's own frame S, metres:
// axis along z, centred at the origin as shape_msgs/SolidPrimitive defines them.
#include "sphereguard/geometry/triangle_mesh.hpp"

namespace sphereguard {

/// Number of sides (>= 8) of a regular polygon around a circle of `radius` whose vertices lie at
/// most `tolerance` farther out than the circle (m); at most 1024.
int enclosing_polygon_sides(double radius, double tolerance);

/// A prism around the cylinder |(x, y)| <= radius, |z| <= length / 2 (m, S): its side faces touch
/// the cylinder, its vertices are at most `tolerance` outside it. InputError unless radius,
/// length and tolerance are positive and finite.
TriangleMesh enclosing_cylinder(double radius, double length, double tolerance);

/// A pyramid around the cone with base radius `radius` at z = -length / 2 and tip at
/// z = +length / 2 (m, S), within `tolerance` of it. InputError as enclosing_cylinder.
TriangleMesh enclosing_cone(double radius, double length, double tolerance);

/// A geodesic polyhedron around the ball |p| <= radius (m, S): every face plane at least `radius`
/// from the centre, every vertex at most `tolerance` outside the sphere (or the finest
/// subdivision, 20480 faces). InputError unless radius and tolerance are positive and finite.
TriangleMesh enclosing_sphere(double radius, double tolerance);

}  // namespace sphereguard
