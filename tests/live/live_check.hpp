#pragma once
// The check of the live queries against brute force, shared by the live tests: a reference list of
// the live centres (W, m), random query bodies near them, and every query compared.
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "sphereguard/live/live_queries.hpp"

namespace sphereguard::testing {

/// Tolerance (m) of a clearance against brute force: float rounding of the offsets near the set.
inline constexpr double kLiveTolerance = 2e-6;

/// Smallest clearance |c - e| - r - R over the centres (+inf for none), double.
inline double brute_live_clearance(const std::vector<Vec3>& centres, double R,
                                   const QuerySphere& body) {
  double best = INFINITY;
  for (const Vec3& e : centres) best = std::min(best, (body.center - e).norm() - body.radius - R);
  return best;
}

/// Bodies: half near random reference centres (within 0.15 m), half anywhere in the reference's
/// bounds grown by 0.5 m; radii in [0, 0.2] m.
inline std::vector<QuerySphere> live_bodies(std::mt19937& rng, const std::vector<Vec3>& centres,
                                            std::size_t count) {
  std::vector<QuerySphere> out;
  if (centres.empty()) return out;
  Vec3 lo = centres[0], hi = centres[0];
  for (const Vec3& c : centres) lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> pick(0, centres.size() - 1);
  for (std::size_t i = 0; i < count; ++i) {
    Vec3 p;
    if (i % 2 == 0) {
      p = centres[pick(rng)] + 0.15 * Vec3(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1);
    } else {
      for (int k = 0; k < 3; ++k) p[k] = lo[k] - 0.5 + u(rng) * (hi[k] - lo[k] + 1.0);
    }
    out.push_back({p, 0.2 * u(rng)});
  }
  return out;
}

/// Bodies at up to `count` centres of a removed part, each just reaching (0.1 mm overlap) its
/// nearest live sphere: the adversarial case of a removal, whose nearest live centre a stale grid
/// cell need not list.
inline std::vector<QuerySphere> grazing_bodies(const std::vector<Vec3>& centres, double R,
                                               const SphereSet& removed, std::size_t count) {
  std::vector<QuerySphere> out;
  if (centres.empty()) return out;
  for (std::size_t k = 0; k < removed.size() && out.size() < count;
       k += std::max<std::size_t>(1, removed.size() / count)) {
    const Vec3 c = removed.center(k);
    const double gap = brute_live_clearance(centres, R, {c, 0.0});
    if (gap + 1e-4 >= 0.0) out.push_back({c, gap + 1e-4});
  }
  return out;
}

/// "" when every live query on `index` matches brute force over `centres` at `bodies`; else what
/// differed. Distance (cutoff 1 m): the clearance within kLiveTolerance, the witness's centre
/// giving it, beyond_cutoff exactly when nothing is within the cutoff (outside a tolerance band);
/// collide: true at every overlap, false beyond padding + 20 um; the batches equal single queries.
inline std::string check_live(const LiveIndex& index, const std::vector<Vec3>& centres,
                              const std::vector<QuerySphere>& bodies) {
  std::ostringstream fail;
  const double R = index.radius();
  const DistanceRequest request;
  const auto batch = distance_batch(index, bodies, 1, request, BatchOptions{1});
  const auto hits = collide_batch(index, bodies, 1, CollideRequest{}, BatchOptions{1});
  for (std::size_t i = 0; i < bodies.size() && fail.tellp() == 0; ++i) {
    const QuerySphere& b = bodies[i];
    const double brute = brute_live_clearance(centres, R, b);
    const DistanceResult d = distance(index, std::span<const QuerySphere>(&b, 1), request);
    const SphereClearance& c = d.bodies[0];
    fail.precision(10);
    if (brute < request.cutoff - kLiveTolerance) {
      if (c.beyond_cutoff || std::abs(c.clearance - brute) > kLiveTolerance) {
        fail << "body " << i << ": clearance " << c.clearance << " vs brute " << brute;
      } else if (std::abs((b.center - index.center(c.witness)).norm() - b.radius - R -
                          c.clearance) > 1e-12) {
        fail << "body " << i << ": witness centre does not give the clearance";
      }
    } else if (brute > request.cutoff + kLiveTolerance && !c.beyond_cutoff) {
      fail << "body " << i << ": within the cutoff, brute " << brute;
    }
    if (batch[i].witness != c.witness || batch[i].clearance != c.clearance)
      fail << "body " << i << ": distance_batch differs";
    const bool hit = collide(index, std::span<const QuerySphere>(&b, 1));
    if (brute < 0.0 && !hit) fail << "body " << i << ": free at an overlap of " << brute;
    if (brute > 2e-5 && hit) fail << "body " << i << ": contact at clearance " << brute;
    if (hits[i] != hit) fail << "body " << i << ": collide_batch differs";
  }
  return fail.str();
}

}  // namespace sphereguard::testing
