#pragma once
// The queries of query/queries.hpp against a LiveIndex: the same requests, results, checks and
// meanings (docs/design.md section 4), over the live spheres of every run; witnesses are live ids
// (live_sphere_id: part and position in the part), for LiveIndex::center.
#include <cstdint>
#include <span>
#include <vector>

#include "sphereguard/live/live_index.hpp"
#include "sphereguard/query/query_types.hpp"

namespace sphereguard {

/// As collide(SphereIndex): true when some body's clearance to some live sphere is below padding +
/// contact_tolerance (+ each run's float rounding allowance); never false at an exact overlap.
bool collide(const LiveIndex& index, std::span<const QuerySphere> bodies,
             const CollideRequest& request = {});

/// As distance(SphereIndex): the clearance of every body to its nearest live sphere (m, W).
DistanceResult distance(const LiveIndex& index, std::span<const QuerySphere> bodies,
                        const DistanceRequest& request = {});

/// Allocation-free distance(): one entry per body into `out` (same size); returns the minimum.
double distance_into(const LiveIndex& index, std::span<const QuerySphere> bodies,
                     const DistanceRequest& request, std::span<SphereClearance> out);

/// Signed distance (m) and gradient of the live spheres' virtual surface at p_W (m, W).
SurfaceDistance surface_distance(const LiveIndex& index, const Vec3& p_W,
                                 const DistanceRequest& request = {});

/// collide() for many configurations (layout as collide_batch on a SphereIndex).
std::vector<std::uint8_t> collide_batch(const LiveIndex& index, std::span<const QuerySphere> bodies,
                                        std::size_t bodies_per_config,
                                        const CollideRequest& request = {},
                                        const BatchOptions& options = {});

/// distance() for many configurations, configuration-major.
std::vector<SphereClearance> distance_batch(const LiveIndex& index,
                                            std::span<const QuerySphere> bodies,
                                            std::size_t bodies_per_config,
                                            const DistanceRequest& request = {},
                                            const BatchOptions& options = {});

}  // namespace sphereguard
