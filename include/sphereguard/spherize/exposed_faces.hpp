#pragma once
// The exposed surface of a union of boxes, as rectangles: faces buried against other boxes removed.
#include <cstddef>
#include <string>
#include <vector>

#include "sphereguard/geometry/structure.hpp"

namespace sphereguard {

/// A closed planar rectangle of exposed surface in W: points origin + a u + b v, a in [0,
/// length_u], b in [0, length_v] (m); `normal` points out of the solid.
struct ExposedRect {
  std::size_t box = 0;  ///< Index of the box whose face this is.
  int axis = 0;         ///< Box axis normal to the face (0, 1, 2).
  int sign = 1;         ///< +1 or -1: which of the two faces along `axis`.
  Vec3 origin = Vec3::Zero();
  Vec3 u = Vec3::UnitX();
  Vec3 v = Vec3::UnitY();
  Vec3 normal = Vec3::UnitZ();
  double length_u = 0.0;
  double length_v = 0.0;
};

/// Exposed rectangles of every box face. A face region is buried where another box with the same
/// orientation occupies the space just outside it; boxes with other orientations bury nothing
/// (their spheres stay, which is safe: the union's extra edges there are concave).
std::vector<ExposedRect> exposed_rectangles(const Structure& structure);

/// "<box name> <+x|-x|...> face": a readable feature label.
std::string face_label(const Structure& structure, const ExposedRect& rect);

}  // namespace sphereguard
