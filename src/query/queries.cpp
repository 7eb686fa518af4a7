#include "sphereguard/query/queries.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "query/entry_checks.hpp"
#include "query/queries_of.hpp"
#include "query/unchecked_queries.hpp"
#include "simd/kernels.hpp"
#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

// Cheap entry checks, one pass with no branch: v - v is 0 for a finite v and NaN otherwise, so the
// sum is 0 exactly when every centre and radius is finite; the detailed checks below run only when
// this one fails.
bool bodies_valid(std::span<const QuerySphere> bodies) noexcept {
  double zero = 0.0, smallest = 0.0;
  for (const QuerySphere& b : bodies) {
    zero += ((b.center.x() - b.center.x()) + (b.center.y() - b.center.y())) +
            ((b.center.z() - b.center.z()) + (b.radius - b.radius));
    smallest = std::min(smallest, b.radius);
  }
  return zero == 0.0 && smallest >= 0.0;
}

// Throws InputError naming the first bad body (and returns when all are good).
[[gnu::cold]] void validate_bodies(std::span<const QuerySphere> bodies) {
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const QuerySphere& b = bodies[i];
    if (b.center.allFinite() && std::isfinite(b.radius) && b.radius >= 0.0) continue;
    const std::string what = "query body " + std::to_string(i);
    for (int k = 0; k < 3; ++k) require_finite(b.center[k], what + " centre");
    require_finite(b.radius, what + " radius");
    throw InputError(what + " radius: expected >= 0, got " + std::to_string(b.radius));
  }
}

// distance_into without its checks: the kernels of this process's instruction set.
double distance_unchecked(const SphereIndex& index, std::span<const QuerySphere> bodies,
                          const DistanceRequest& request, std::span<SphereClearance> out) noexcept {
  return internal::kernels().distance_bodies(index, bodies, request, out);
}

}  // namespace

namespace internal {

void check_bodies(std::span<const QuerySphere> bodies) {
  if (!bodies_valid(bodies)) validate_bodies(bodies);
}

void validate_batch(std::span<const QuerySphere> bodies, std::size_t per_config,
                    const BatchOptions& options) {
  if (per_config == 0) throw InputError("batch: bodies_per_config must be positive");
  if (options.threads < 0) {
    throw InputError("threads: expected 0 (all cores) or a positive count, got " +
                     std::to_string(options.threads));
  }
  if (bodies.size() % per_config != 0) {
    throw InputError("batch: " + std::to_string(bodies.size()) +
                     " bodies is not a whole number of configurations of " +
                     std::to_string(per_config));
  }
  check_bodies(bodies);
}

void validate_distance_request(const DistanceRequest& request) {
  if (request.cutoff > 0.0 && request.cutoff <= std::numeric_limits<double>::max()) return;
  require_positive(request.cutoff, "distance cutoff");
}

void validate_collide_request(const CollideRequest& request) {
  constexpr double kMax = std::numeric_limits<double>::max();
  if (std::abs(request.padding) <= kMax && request.contact_tolerance >= 0.0 &&
      request.contact_tolerance <= kMax)
    return;
  require_finite(request.padding, "collide padding");
  require_finite(request.contact_tolerance, "collide contact tolerance");
  throw InputError("collide contact tolerance: expected >= 0");
}

bool collide_unchecked(const SphereIndex& index, std::span<const QuerySphere> bodies,
                       const CollideRequest& request) noexcept {
  return kernels().collide_bodies(index, bodies, request);
}

}  // namespace internal

bool collide(const SphereIndex& index, std::span<const QuerySphere> bodies,
             const CollideRequest& request) {
  internal::check_bodies(bodies);
  internal::validate_collide_request(request);
  return internal::collide_unchecked(index, bodies, request);
}

double distance_into(const SphereIndex& index, std::span<const QuerySphere> bodies,
                     const DistanceRequest& request, std::span<SphereClearance> out) {
  internal::check_bodies(bodies);
  internal::validate_distance_request(request);
  if (out.size() != bodies.size())
    throw InputError("distance_into: out must have one entry a body");
  return distance_unchecked(index, bodies, request, out);
}

DistanceResult distance(const SphereIndex& index, std::span<const QuerySphere> bodies,
                        const DistanceRequest& request) {
  return internal::distance_of(index, bodies, request);
}

int nearest_body(std::span<const SphereClearance> clearances) {
  int best = -1;
  for (std::size_t i = 0; i < clearances.size(); ++i) {
    if (best < 0 || clearances[i].clearance < clearances[static_cast<std::size_t>(best)].clearance)
      best = static_cast<int>(i);
  }
  return best;
}

SurfaceDistance surface_distance(const SphereIndex& index, const Vec3& p_W,
                                 const DistanceRequest& request) {
  return internal::surface_distance_of(index, p_W, request, [&](std::int64_t w) {
    return index.spheres().center(static_cast<std::size_t>(w));
  });
}

std::vector<std::uint8_t> collide_batch(const SphereIndex& index,
                                        std::span<const QuerySphere> bodies,
                                        std::size_t bodies_per_config,
                                        const CollideRequest& request,
                                        const BatchOptions& options) {
  return internal::collide_batch_of(bodies, bodies_per_config, request, options,
                                    [&](std::span<const QuerySphere> config) {
                                      return internal::collide_unchecked(index, config, request);
                                    });
}

std::vector<SphereClearance> distance_batch(const SphereIndex& index,
                                            std::span<const QuerySphere> bodies,
                                            std::size_t bodies_per_config,
                                            const DistanceRequest& request,
                                            const BatchOptions& options) {
  return internal::distance_batch_of(
      bodies, bodies_per_config, request, options,
      [&](std::span<const QuerySphere> config, std::span<SphereClearance> out) {
        distance_unchecked(index, config, request, out);
      });
}

}  // namespace sphereguard
