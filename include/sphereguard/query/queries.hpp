#pragma once
// Collision, clearance and virtual-surface distance queries against an indexed sphere set.
#include <cstdint>
#include <span>
#include <vector>

#include "sphereguard/query/query_types.hpp"
#include "sphereguard/spheres/sphere_index.hpp"

namespace sphereguard {

/// True when some body has clearance < padding + contact_tolerance (+ the index's float rounding
/// allowance, SphereIndex::rounding_allowance) to some environment sphere; never false when an
/// exact (double) clearance is < padding, at any coordinates. InputError on non-finite centres or
/// negative radii.
bool collide(const SphereIndex& index, std::span<const QuerySphere> bodies,
             const CollideRequest& request = {});

/// Clearance of every body with its nearest environment sphere as witness, and the minimum.
DistanceResult distance(const SphereIndex& index, std::span<const QuerySphere> bodies,
                        const DistanceRequest& request = {});

/// Allocation-free form of distance(): writes one entry per body into `out` (same size);
/// returns the minimum clearance (cutoff when every body is beyond it).
double distance_into(const SphereIndex& index, std::span<const QuerySphere> bodies,
                     const DistanceRequest& request, std::span<SphereClearance> out);

/// The body with the smallest clearance (the first of equals); -1 when there are none.
int nearest_body(std::span<const SphereClearance> clearances);

/// Signed distance and gradient of the virtual surface at p_W.
SurfaceDistance surface_distance(const SphereIndex& index, const Vec3& p_W,
                                 const DistanceRequest& request = {});

/// Collide for many configurations: `bodies` holds bodies_per_config bodies for each
/// configuration, one after another; returns 1 (collision) or 0 per configuration.
std::vector<std::uint8_t> collide_batch(const SphereIndex& index,
                                        std::span<const QuerySphere> bodies,
                                        std::size_t bodies_per_config,
                                        const CollideRequest& request = {},
                                        const BatchOptions& options = {});

/// Distance for many configurations (layout as collide_batch); returns the clearances of every
/// body, configuration-major.
std::vector<SphereClearance> distance_batch(const SphereIndex& index,
                                            std::span<const QuerySphere> bodies,
                                            std::size_t bodies_per_config,
                                            const DistanceRequest& request = {},
                                            const BatchOptions& options = {});

}  // namespace sphereguard
