#include "sphereguard/live/live_queries.hpp"

#include <cmath>

#include "query/entry_checks.hpp"
#include "query/queries_of.hpp"
#include "query/unchecked_queries.hpp"
#include "simd/kernels.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/query/queries.hpp"

namespace sphereguard {

namespace {

// The nearest live centre to p_I (frame I, float) with squared distance < best2 over every run:
// best2 shrinks, `run` and `position` name the winner (unchanged when no run has a nearer one).
void nearest_live(const LiveIndex& index, const float* p_I, float& best2, std::size_t& run,
                  std::int32_t& position) noexcept {
  const auto& runs = index.runs();
  for (std::size_t r = 0; r < runs.size(); ++r) {
    std::int32_t witness = -1;
    internal::kernels().nearest_points(runs[r]->index, p_I, 3, 1, 1, &best2, &witness);
    if (witness >= 0) {
      run = r;
      position = witness;
    }
  }
}

double live_distance_unchecked(const LiveIndex& index, std::span<const QuerySphere> bodies,
                               const DistanceRequest& request, std::span<SphereClearance> out) {
  const double R = index.radius();
  double minimum = request.cutoff;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const QuerySphere& body = bodies[i];
    const double limit = body.radius + R + request.cutoff;
    const Vec3 d = body.center - index.origin();  // in double, then rounded as the runs store
    const float p[3] = {static_cast<float>(d.x()), static_cast<float>(d.y()),
                        static_cast<float>(d.z())};
    float best2 = static_cast<float>(limit * limit);
    std::size_t run = 0;
    std::int32_t position = -1;
    nearest_live(index, p, best2, run, position);
    SphereClearance& c = out[i];
    c.beyond_cutoff = position < 0;
    c.witness = -1;
    if (c.beyond_cutoff) {
      c.clearance = request.cutoff;
      continue;
    }
    const LiveRun& winner = *index.runs()[run];
    c.witness = winner.ids[static_cast<std::size_t>(position)];
    const Vec3 e = winner.index.spheres().center(static_cast<std::size_t>(position));
    c.clearance = (body.center - e).norm() - body.radius - R;
    minimum = std::min(minimum, c.clearance);
  }
  return minimum;
}

bool live_collide_unchecked(const LiveIndex& index, std::span<const QuerySphere> bodies,
                            const CollideRequest& request) noexcept {
  for (const auto& run : index.runs()) {
    if (internal::collide_unchecked(run->index, bodies, request)) return true;
  }
  return false;
}

}  // namespace

bool collide(const LiveIndex& index, std::span<const QuerySphere> bodies,
             const CollideRequest& request) {
  internal::check_bodies(bodies);
  internal::validate_collide_request(request);
  return live_collide_unchecked(index, bodies, request);
}

double distance_into(const LiveIndex& index, std::span<const QuerySphere> bodies,
                     const DistanceRequest& request, std::span<SphereClearance> out) {
  internal::check_bodies(bodies);
  internal::validate_distance_request(request);
  if (out.size() != bodies.size())
    throw InputError("distance_into: out must have one entry a body");
  return live_distance_unchecked(index, bodies, request, out);
}

DistanceResult distance(const LiveIndex& index, std::span<const QuerySphere> bodies,
                        const DistanceRequest& request) {
  return internal::distance_of(index, bodies, request);
}

SurfaceDistance surface_distance(const LiveIndex& index, const Vec3& p_W,
                                 const DistanceRequest& request) {
  return internal::surface_distance_of(index, p_W, request,
                                       [&](std::int64_t w) { return index.center(w); });
}

std::vector<std::uint8_t> collide_batch(const LiveIndex& index, std::span<const QuerySphere> bodies,
                                        std::size_t bodies_per_config,
                                        const CollideRequest& request,
                                        const BatchOptions& options) {
  return internal::collide_batch_of(bodies, bodies_per_config, request, options,
                                    [&](std::span<const QuerySphere> config) {
                                      return live_collide_unchecked(index, config, request);
                                    });
}

std::vector<SphereClearance> distance_batch(const LiveIndex& index,
                                            std::span<const QuerySphere> bodies,
                                            std::size_t bodies_per_config,
                                            const DistanceRequest& request,
                                            const BatchOptions& options) {
  return internal::distance_batch_of(
      bodies, bodies_per_config, request, options,
      [&](std::span<const QuerySphere> config, std::span<SphereClearance> out) {
        live_distance_unchecked(index, config, request, out);
      });
}

}  // namespace sphereguard
