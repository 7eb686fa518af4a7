#pragma once
// Bounds spherize's work by the input's size before any geometry is built: the coordinate rule on
// every item, then an estimate of the sphere count from the surface area and the spacing.
#include "sphereguard/geometry/structure.hpp"

namespace sphereguard::internal {

/// InputError unless every box, mesh vertex and cloud point keeps the coordinate rule
/// (core/world_range.hpp), and unless the spheres estimated at face spacing `spacing` (m) are at
/// most `max_spheres`; the message gives the estimate, the surface and the likely unit mistake.
/// An empty structure (no box, mesh or cloud) is refused: there is nothing to protect.
void check_structure_size(const Structure& structure, double spacing, double max_spheres);

}  // namespace sphereguard::internal
