#pragma once
// The virtual surface as a triangle mesh: the boundary of the union of the environment spheres,
// extracted from a sampled distance field with marching tetrahedra.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>

#include "sphereguard/core/types.hpp"
#include "sphereguard/geometry/triangle_mesh.hpp"
#include "sphereguard/spheres/sphere_set.hpp"

namespace sphereguard {

/// Parameters of virtual_surface_mesh; the defaults suit the paper's R = 0.02 m.
struct VirtualSurfaceOptions {
  /// Grid spacing h (m, finite, > 0). Vertices lie within 0.4 h^2 / R of a lone sphere and
  /// within about h where spheres cross (f has a crease there); an isolated sphere takes about
  /// 110 (R / h)^2 triangles.
  double resolution = 0.01;
  /// Largest grid accepted (samples): a bigger one is an InputError asking for a coarser
  /// resolution. Memory is O(one z layer) for the field plus the output mesh.
  std::uint64_t max_samples = 200'000'000;
  /// Optional, called after each z layer of cells with (layers done, layers in total).
  std::function<void(std::size_t, std::size_t)> progress;
};

/// The sample grid that virtual_surface_mesh uses: samples at origin + h * (i, j, k).
struct VirtualSurfaceGrid {
  Vec3 origin = Vec3::Zero();             ///< sample (0, 0, 0), world frame (m)
  double resolution = 0.0;                ///< h (m)
  std::array<std::int64_t, 3> samples{};  ///< samples along x, y, z (all 0 for no spheres)
  std::uint64_t sample_count() const noexcept {
    return static_cast<std::uint64_t>(samples[0] * samples[1] * samples[2]);
  }
};

/// The grid covering the spheres' bounds plus a margin of 2 h on every side, centred on them.
/// InputError for a bad resolution or a grid above options.max_samples.
VirtualSurfaceGrid virtual_surface_grid(const SphereSet& spheres,
                                        const VirtualSurfaceOptions& options);

/// Boundary of the union of the spheres: the zero level set of f(x) = min_j |x - e_j| - R,
/// sampled on virtual_surface_grid and extracted with marching tetrahedra (6 per cube, around
/// the main diagonal). The mesh is indexed (neighbouring cells share vertices), closed, and
/// oriented outward (towards increasing f). Empty set -> empty mesh. InputError as for the grid,
/// or if the mesh would exceed 2^32 - 1 vertices.
TriangleMesh virtual_surface_mesh(const SphereSet& spheres, const VirtualSurfaceOptions& options);

}  // namespace sphereguard
