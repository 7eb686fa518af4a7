#pragma once
// Spheres for a structure with scanned clouds: the CAD (boxes, meshes) spherized for the scan's
// offset, plus the clouds' points off the CAD (docs/safety.md section 8).
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard::internal {

/// spherize() for a structure whose `clouds` is not empty.
SpherizeResult spherize_with_clouds(const Structure& structure, const SpherizeOptions& options);

/// spherize() of the boxes and meshes only (clouds ignored), the set's index frame at origin_W (m).
SpherizeResult spherize_cad(const Structure& structure, const SpherizeOptions& options,
                            const Vec3& origin_W);

}  // namespace sphereguard::internal
