#pragma once
// The queries built on distance_into, for any index that has one (SphereIndex, LiveIndex): one
// body of code for both. Internal; W frame, metres.
#include <cmath>
#include <cstdint>
#include <span>

#include "sphereguard/query/queries.hpp"
#include "sphereguard/query/query_types.hpp"

namespace sphereguard::internal {

/// distance(): every body's clearance (distance_into, which checks the input), the minimum and
/// the body that has it.
template <class Index>
DistanceResult distance_of(const Index& index, std::span<const QuerySphere> bodies,
                           const DistanceRequest& request) {
  DistanceResult result;
  result.bodies.resize(bodies.size());
  result.min_clearance = distance_into(index, bodies, request, result.bodies);
  result.min_body = nearest_body(result.bodies);
  return result;
}

/// The signed distance of the virtual surface at p_W: `distance_into(index, ...)` for the point,
/// `centre_of(witness)` the witness sphere's centre (W, m).
template <class Index, class CentreOf>
SurfaceDistance surface_distance_of(const Index& index, const Vec3& p_W,
                                    const DistanceRequest& request, CentreOf centre_of) {
  const QuerySphere point{p_W, 0.0};
  SphereClearance clearance;
  distance_into(index, std::span<const QuerySphere>(&point, 1), request,
                std::span<SphereClearance>(&clearance, 1));
  SurfaceDistance out;
  out.distance = clearance.clearance;
  out.witness = clearance.witness;
  out.beyond_cutoff = clearance.beyond_cutoff;
  if (!clearance.beyond_cutoff) {
    const Vec3 away = p_W - centre_of(clearance.witness);
    const double norm = away.norm();
    if (norm > 0.0) out.gradient = away / norm;
  }
  return out;
}

}  // namespace sphereguard::internal
