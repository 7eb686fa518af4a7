#pragma once
// Brute-force references for the query tests: plain double-precision loops over every sphere.
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "sphereguard/query/query_types.hpp"
#include "sphereguard/spheres/sphere_set.hpp"

namespace sphereguard::testing {

/// Smallest clearance |c - e_j| - r - R over all spheres (double), +inf for an empty set.
inline double brute_clearance(const SphereSet& set, const QuerySphere& body) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < set.size(); ++j) {
    best = std::min(best, (body.center - set.center(j)).norm() - body.radius - set.radius());
  }
  return best;
}

/// Random spheres: uniform in a cube of side `extent` centred at the origin.
inline SphereSet random_cube_set(std::mt19937& rng, std::size_t n, double radius, double extent) {
  std::uniform_real_distribution<double> u(-extent / 2, extent / 2);
  SphereSet set(radius);
  for (std::size_t i = 0; i < n; ++i) set.add(Vec3(u(rng), u(rng), u(rng)));
  return set;
}

/// Random spheres on a few planes (like a spherized structure).
inline SphereSet random_plane_set(std::mt19937& rng, std::size_t n, double radius) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> plane(0, 2);
  SphereSet set(radius);
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 p(u(rng), u(rng), u(rng));
    p[plane(rng)] = 0.3 * plane(rng);
    set.add(p);
  }
  return set;
}

/// A random_plane_set of n spheres of a random radius (5 to 50 mm) over about 2 m, turned by a
/// random rotation about the world origin, moved by `offset` (m) and stored about origin_W (m).
inline SphereSet turned_plane_set(std::mt19937& rng, std::size_t n, const Vec3& offset,
                                  const Vec3& origin_W) {
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Quaterniond turn = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
  const double radius = std::uniform_real_distribution<double>(0.005, 0.05)(rng);
  const SphereSet flat = random_plane_set(rng, n, radius);
  SphereSet out(radius, origin_W);
  for (std::size_t j = 0; j < flat.size(); ++j) out.add(turn * flat.center(j) + offset);
  return out;
}

/// The spheres of `set` moved by `by` (m), stored in a set whose index frame is at origin_W (m).
inline SphereSet translated(const SphereSet& set, const Vec3& by, const Vec3& origin_W) {
  SphereSet out(set.radius(), origin_W);
  for (std::size_t j = 0; j < set.size(); ++j) out.add(set.center(j) + by);
  return out;
}

}  // namespace sphereguard::testing
