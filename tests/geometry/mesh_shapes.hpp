#pragma once
// Small closed meshes for tests: an axis-aligned box with outward triangles, and its ASCII STL.
#include <cstdint>
#include <string>

#include "sphereguard/geometry/triangle_mesh.hpp"

namespace sphereguard::testing {

/// The closed box centre +- h (m) as 12 triangles, counter-clockwise from outside.
inline TriangleMesh box_mesh(const Vec3& center, const Vec3& h) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.push_back(center + Vec3((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(),
                                       (i & 4 ? 1 : -1) * h.z()));
  }
  const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

/// `mesh` as an ASCII STL (zero normals; readers recompute them).
inline std::string ascii_stl(const TriangleMesh& mesh) {
  std::string out = "solid test\n";
  for (const auto& t : mesh.triangles) {
    out += "facet normal 0 0 0\nouter loop\n";
    for (const std::uint32_t v : t) {
      const Vec3& p = mesh.vertices[v];
      out += "vertex " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " +
             std::to_string(p.z()) + "\n";
    }
    out += "endloop\nendfacet\n";
  }
  return out + "endsolid test\n";
}

}  // namespace sphereguard::testing
