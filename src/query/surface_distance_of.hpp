#pragma once
// surface_distance for any index with a distance_into and a way to name a witness's centre: the
// one body of the point p, then the gradient away from the witness (W, m). Internal.
#include <cmath>
#include <cstdint>
#include <span>

#include "sphereguard/query/query_types.hpp"

namespace sphereguard::internal {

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
