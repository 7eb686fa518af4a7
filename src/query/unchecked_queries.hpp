#pragma once
// Engine code: collide without the entry checks, for the library's own loops (planner, path
// tracker, pose solver, batches). Their bodies come from forward kinematics of a robot whose sphere
// radii were checked when it was loaded (robot_spheres), and their requests were checked where they
// entered (plan options, batch calls), so nothing is checked again per query.
#include <span>

#include "sphereguard/query/query_types.hpp"
#include "sphereguard/spheres/sphere_index.hpp"

namespace sphereguard::internal {

/// collide() without its checks. Requires finite radii >= 0, a finite request.padding and a finite
/// request.contact_tolerance >= 0. A body whose centre (W, m) is not finite counts as contact (the
/// safe side) instead of raising InputError.
bool collide_unchecked(const SphereIndex& index, std::span<const QuerySphere> bodies,
                       const CollideRequest& request) noexcept;

/// The entry checks of collide() and distance() on their requests, for other entries (the
/// configuration batches): InputError for a non-finite padding, a contact tolerance that is not
/// finite and >= 0, or a cutoff that is not finite and > 0.
void validate_collide_request(const CollideRequest& request);
void validate_distance_request(const DistanceRequest& request);

}  // namespace sphereguard::internal
