#pragma once
// Indexed triangle meshes (the exported virtual surface): shared vertices, outward orientation.
#include <array>
#include <cstdint>
#include <vector>

#include "sphereguard/core/types.hpp"

namespace sphereguard {

/// An indexed triangle mesh in the world frame (m); every triangle is counter-clockwise seen
/// from outside, so its right-hand normal points outward.
struct TriangleMesh {
  std::vector<Vec3> vertices;  ///< vertex positions p_WV (m, world frame)
  std::vector<std::array<std::uint32_t, 3>>
      triangles;  ///< indices into `vertices`, CCW from outside

  bool empty() const noexcept { return triangles.empty(); }
};

/// Sum of the triangle areas (m^2).
double mesh_area(const TriangleMesh& mesh);

/// Enclosed volume by the divergence theorem (m^3): exact for a closed mesh, positive when the
/// triangles face outward; meaningless for an open mesh.
double mesh_volume(const TriangleMesh& mesh);

}  // namespace sphereguard
