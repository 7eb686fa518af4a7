#pragma once
// The queries built on distance_into, for any index that has one (SphereIndex, LiveIndex): one
// body of code for both. Internal; W frame, metres.
#include <cmath>
#include <cstdint>
#include <span>

#include <vector>

#include "query/entry_checks.hpp"
#include "query/unchecked_queries.hpp"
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

/// collide_batch(): one flag a configuration of bodies_per_config bodies, each from
/// `collide_unchecked(bodies of the configuration)` (the input checked here, once).
template <class CollideUnchecked>
std::vector<std::uint8_t> collide_batch_of(std::span<const QuerySphere> bodies,
                                           std::size_t bodies_per_config,
                                           const CollideRequest& request,
                                           const BatchOptions& options,
                                           CollideUnchecked collide_unchecked) {
  validate_batch(bodies, bodies_per_config, options);
  validate_collide_request(request);
  std::vector<std::uint8_t> out(bodies.size() / bodies_per_config, 0);
  parallel_configs(out.size(), options, [&](std::size_t c) {
    out[c] = collide_unchecked(bodies.subspan(c * bodies_per_config, bodies_per_config));
  });
  return out;
}

/// distance_batch(): every body's clearance, a configuration's bodies at a time from
/// `distance_unchecked(bodies, out)` (the input checked here, once).
template <class DistanceUnchecked>
std::vector<SphereClearance> distance_batch_of(std::span<const QuerySphere> bodies,
                                               std::size_t bodies_per_config,
                                               const DistanceRequest& request,
                                               const BatchOptions& options,
                                               DistanceUnchecked distance_unchecked) {
  validate_batch(bodies, bodies_per_config, options);
  validate_distance_request(request);
  std::vector<SphereClearance> out(bodies.size());
  parallel_configs(bodies.size() / bodies_per_config, options, [&](std::size_t c) {
    const std::size_t first = c * bodies_per_config;
    distance_unchecked(bodies.subspan(first, bodies_per_config),
                       std::span<SphereClearance>(out).subspan(first, bodies_per_config));
  });
  return out;
}

}  // namespace sphereguard::internal
