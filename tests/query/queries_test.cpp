#include "sphereguard/query/queries.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"
#include "support/brute_force.hpp"

namespace sphereguard {
namespace {

using testing::brute_clearance;

constexpr double kTol = 2e-5;  // m: float storage of centres vs the double reference

std::vector<QuerySphere> random_bodies(std::mt19937& rng, std::size_t n, double extent) {
  std::uniform_real_distribution<double> u(-extent / 2, extent / 2);
  std::uniform_real_distribution<double> radius(0.0, 0.2);
  std::vector<QuerySphere> bodies(n);
  for (auto& b : bodies) {
    b.center = Vec3(u(rng), u(rng), u(rng));
    b.radius = (rng() % 4 == 0) ? 0.0 : radius(rng);  // some points
  }
  return bodies;
}

// Distance and collide against brute force for one set and many random bodies.
void check_against_brute_force(const SphereIndex& index, const std::vector<QuerySphere>& bodies,
                               double cutoff) {
  const DistanceRequest request{cutoff};
  const DistanceResult result = distance(index, bodies, request);
  ASSERT_EQ(result.bodies.size(), bodies.size());
  double brute_min = cutoff;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const double expected = brute_clearance(index.spheres(), bodies[i]);
    const SphereClearance& got = result.bodies[i];
    brute_min = std::min(brute_min, expected);
    if (expected < cutoff - kTol) {
      ASSERT_FALSE(got.beyond_cutoff) << "body " << i;
      EXPECT_NEAR(got.clearance, expected, kTol) << "body " << i;
      // The witness realises the reported clearance.
      const Vec3 e = index.spheres().center(static_cast<std::size_t>(got.witness));
      EXPECT_NEAR((bodies[i].center - e).norm() - bodies[i].radius - index.radius(), got.clearance,
                  1e-12);
    } else if (expected > cutoff + kTol) {
      EXPECT_TRUE(got.beyond_cutoff) << "body " << i;
      EXPECT_EQ(got.witness, -1);
      EXPECT_EQ(got.clearance, cutoff);
    }
    // Collide for this body alone: clear-cut cases must agree with brute force.
    const QuerySphere one[1] = {bodies[i]};
    const bool hit = collide(index, one);
    if (expected < -kTol) {
      EXPECT_TRUE(hit) << "body " << i << " clearance " << expected;
    }
    if (expected > kTol) {
      EXPECT_FALSE(hit) << "body " << i << " clearance " << expected;
    }
  }
  EXPECT_NEAR(result.min_clearance, brute_min, kTol);
}

TEST(Queries, RandomCubeSetsMatchBruteForce) {
  std::mt19937 rng(42);
  for (const std::size_t n : {1u, 2u, 17u, 300u, 4000u}) {
    SphereIndex index(testing::random_cube_set(rng, n, 0.02, 2.0));
    check_against_brute_force(index, random_bodies(rng, 300, 3.0), 1.0);
  }
}

TEST(Queries, PlaneSetsMatchBruteForceAtSeveralCutoffs) {
  std::mt19937 rng(5);
  SphereIndex index(testing::random_plane_set(rng, 6000, 0.02));
  for (const double cutoff : {0.05, 0.3, 1.0, 5.0}) {
    check_against_brute_force(index, random_bodies(rng, 300, 2.5), cutoff);
  }
}

TEST(Queries, MoreBodiesThanLanes) {
  std::mt19937 rng(9);
  SphereIndex index(testing::random_plane_set(rng, 1000, 0.02));
  check_against_brute_force(index, random_bodies(rng, 37, 2.5), 1.0);
}

// Bodies placed at contact distance, +- `spread` (m), from random spheres of the set (W).
std::vector<QuerySphere> bodies_at_contact(const SphereSet& set, std::mt19937& rng, std::size_t n,
                                           double spread) {
  std::uniform_int_distribution<std::size_t> pick(0, set.size() - 1);
  std::uniform_real_distribution<double> delta(-spread, spread), radius(0.0, 0.2);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<QuerySphere> bodies(n);
  for (QuerySphere& b : bodies) {
    b.radius = rng() % 4 == 0 ? 0.0 : radius(rng);
    const Vec3 u = Vec3(g(rng), g(rng), g(rng)).normalized();
    b.center = set.center(pick(rng)) + (b.radius + set.radius() + delta(rng)) * u;
  }
  return bodies;
}

TEST(Queries, CollideIsConservativeFarFromTheOrigin) {
  // Sets around georeferenced (UTM) and 1e5 m positions, stored about a nearby origin or, the old
  // way, about the world origin (float steps of 7.8 mm and 0.5 m): collide must never say free when
  // the exact clearance to the stored centres is below the padding, and must say free once it
  // exceeds padding + contact tolerance + the index's rounding allowance.
  std::mt19937 rng(77);
  const SphereSet base = testing::random_plane_set(rng, 3000, 0.02);
  for (const Vec3& at : {Vec3(512345.6, 6012345.7, 45.2), Vec3(1e5, 1e5, 0.0)}) {
    for (const bool near_origin : {true, false}) {
      SCOPED_TRACE(::testing::Message() << at.transpose() << (near_origin ? " near" : " origin 0"));
      const Vec3 origin = near_origin ? Vec3(at.array().round()) : Vec3::Zero();
      const SphereIndex index(testing::translated(base, at, origin));
      const double allowance = index.rounding_allowance(0.3);
      if (near_origin) {
        EXPECT_LT(allowance, 1e-5);
      }
      for (const double padding : {0.0, 0.01}) {
        const CollideRequest request{padding};
        std::size_t hits = 0, misses = 0;
        for (const QuerySphere& b :
             bodies_at_contact(index.spheres(), rng, 3000, padding + 3.0 * allowance + 0.01)) {
          const double c = brute_clearance(index.spheres(), b);
          const bool hit = collide(index, std::span(&b, 1), request);
          if (c < padding) {
            EXPECT_TRUE(hit) << "clearance " << c;
            ++hits;
          } else if (c > padding + request.contact_tolerance + 2.0 * allowance) {
            EXPECT_FALSE(hit) << "clearance " << c;
            ++misses;
          }
        }
        EXPECT_GT(hits, 100u);  // not vacuous: both sides of the padding are probed
        EXPECT_GT(misses, 20u);
      }
    }
  }
}

TEST(Queries, FloatKernelWithoutTheAllowanceMissesContactsAtFloatWorldCentres) {
  // Negative control of the allowance: at 1e5 m with the centres stored about the world origin,
  // the plain float test (query rounded to float, contact at r + R + tolerance) misses contacts
  // that are real in double; collide, with its allowance, catches every one.
  std::mt19937 rng(78);
  const SphereSet base = testing::random_plane_set(rng, 500, 0.02);
  const SphereIndex index(testing::translated(base, Vec3(1e5, 1e5, 0.0), Vec3::Zero()));
  const SphereSet& s = index.spheres();
  std::size_t missed = 0;
  for (const QuerySphere& b : bodies_at_contact(s, rng, 3000, 0.01)) {
    const double c = brute_clearance(s, b);
    if (c >= 0.0) continue;
    const float p[3] = {static_cast<float>(b.center.x()), static_cast<float>(b.center.y()),
                        static_cast<float>(b.center.z())};
    const double limit = b.radius + s.radius() + 1e-6;
    bool plain = false;
    for (std::size_t j = 0; j < s.size() && !plain; ++j) {
      const float dx = s.x()[j] - p[0], dy = s.y()[j] - p[1], dz = s.z()[j] - p[2];
      plain = dx * dx + dy * dy + dz * dz < static_cast<float>(limit * limit);
    }
    missed += !plain;
    EXPECT_TRUE(collide(index, std::span(&b, 1))) << "clearance " << c;
  }
  EXPECT_GT(missed, 10u);
}

TEST(Queries, EmptySetIsBeyondCutoffAndNeverCollides) {
  SphereIndex index(SphereSet(0.02));
  const QuerySphere bodies[2] = {{Vec3(0, 0, 0), 0.1}, {Vec3(1, 2, 3), 0.0}};
  const DistanceResult result = distance(index, bodies);
  for (const auto& c : result.bodies) {
    EXPECT_TRUE(c.beyond_cutoff);
    EXPECT_EQ(c.clearance, 1.0);
  }
  EXPECT_EQ(result.min_clearance, 1.0);
  EXPECT_FALSE(collide(index, bodies));
}

TEST(Queries, NoBodies) {
  std::mt19937 rng(1);
  SphereIndex index(testing::random_plane_set(rng, 100, 0.02));
  const DistanceResult result = distance(index, std::span<const QuerySphere>());
  EXPECT_TRUE(result.bodies.empty());
  EXPECT_EQ(result.min_body, -1);
  EXPECT_FALSE(collide(index, std::span<const QuerySphere>()));
}

TEST(Queries, CoincidentCentres) {
  SphereSet set(0.02);
  for (int i = 0; i < 50; ++i) set.add(Vec3(0.25, 0.5, -0.125));
  SphereIndex index(set);
  const QuerySphere body[1] = {{Vec3(0.25, 0.5, 0.875), 0.5}};
  const DistanceResult result = distance(index, body);
  EXPECT_NEAR(result.min_clearance, 1.0 - 0.5 - 0.02, 1e-9);
  std::mt19937 rng(2);
  check_against_brute_force(index, random_bodies(rng, 100, 2.0), 1.0);
}

TEST(Queries, FarAwayRobotIsBeyondCutoff) {
  std::mt19937 rng(4);
  SphereIndex index(testing::random_plane_set(rng, 1000, 0.02));
  const QuerySphere body[1] = {{Vec3(1000.0, -500.0, 20.0), 0.2}};
  const DistanceResult result = distance(index, body);
  EXPECT_TRUE(result.bodies[0].beyond_cutoff);
  EXPECT_EQ(result.min_clearance, 1.0);
  EXPECT_FALSE(collide(index, body));
  // A large cutoff makes it exact again.
  const DistanceResult far = distance(index, body, DistanceRequest{5000.0});
  EXPECT_FALSE(far.bodies[0].beyond_cutoff);
  EXPECT_NEAR(far.min_clearance, brute_clearance(index.spheres(), body[0]), 1e-3);
}

TEST(Queries, ExactlyTouchingSpheresCollideWithZeroClearance) {
  // Exactly representable values: |c - e| = 1.5 = R + r.
  SphereSet set(0.5);
  set.add(Vec3(0.0, 0.0, 0.0));
  set.add(Vec3(10.0, 0.0, 0.0));
  SphereIndex index(set);
  const QuerySphere touching[1] = {{Vec3(1.5, 0.0, 0.0), 1.0}};
  EXPECT_TRUE(collide(index, touching));
  EXPECT_EQ(distance(index, touching).min_clearance, 0.0);
  const QuerySphere apart[1] = {{Vec3(1.5 + 1e-4, 0.0, 0.0), 1.0}};
  EXPECT_FALSE(collide(index, apart));
  // Padding demands extra clearance.
  EXPECT_TRUE(collide(index, apart, CollideRequest{2e-4}));
}

TEST(Queries, RejectsNonFiniteAndNegativeInput) {
  std::mt19937 rng(6);
  SphereIndex index(testing::random_plane_set(rng, 100, 0.02));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const QuerySphere bad_centre[1] = {{Vec3(0.0, nan, 0.0), 0.1}};
  const QuerySphere inf_centre[1] = {{Vec3(inf, 0.0, 0.0), 0.1}};
  const QuerySphere bad_radius[1] = {{Vec3(0.0, 0.0, 0.0), -0.1}};
  const QuerySphere nan_radius[1] = {{Vec3(0.0, 0.0, 0.0), nan}};
  for (const auto* body : {bad_centre, inf_centre, bad_radius, nan_radius}) {
    EXPECT_THROW(distance(index, std::span<const QuerySphere>(body, 1)), InputError);
    EXPECT_THROW(collide(index, std::span<const QuerySphere>(body, 1)), InputError);
  }
  const QuerySphere good[1] = {{Vec3(0.0, 0.0, 0.0), 0.1}};
  EXPECT_THROW(distance(index, good, DistanceRequest{nan}), InputError);
  EXPECT_THROW(distance(index, good, DistanceRequest{-1.0}), InputError);
  EXPECT_THROW(collide(index, good, CollideRequest{inf}), InputError);
  EXPECT_THROW(surface_distance(index, Vec3(nan, 0.0, 0.0)), InputError);
}

TEST(SurfaceDistance, SignedDistanceAndGradientMatchBruteForce) {
  std::mt19937 rng(8);
  SphereIndex index(testing::random_plane_set(rng, 3000, 0.02));
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  int checked_gradients = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 x(u(rng), u(rng), u(rng));
    const SurfaceDistance sd = surface_distance(index, x);
    const double expected = brute_clearance(index.spheres(), {x, 0.0});
    ASSERT_FALSE(sd.beyond_cutoff);
    EXPECT_NEAR(sd.distance, expected, kTol);
    EXPECT_NEAR(sd.gradient.norm(), 1.0, 1e-12);
    // Central differences of the brute-force field agree where the nearest sphere is unambiguous.
    const double h = 1e-5;
    Vec3 numeric;
    for (int k = 0; k < 3; ++k) {
      Vec3 step = Vec3::Zero();
      step[k] = h;
      numeric[k] = (brute_clearance(index.spheres(), {x + step, 0.0}) -
                    brute_clearance(index.spheres(), {x - step, 0.0})) /
                   (2 * h);
    }
    if (std::abs(numeric.norm() - 1.0) < 1e-3) {
      EXPECT_LT((numeric - sd.gradient).norm(), 1e-3) << "point " << i;
      ++checked_gradients;
    }
  }
  EXPECT_GT(checked_gradients, 350);
}

TEST(SurfaceDistance, InsideASphereIsNegative) {
  SphereSet set(0.5);
  set.add(Vec3(1.0, 1.0, 1.0));
  SphereIndex index(set);
  const SurfaceDistance sd = surface_distance(index, Vec3(1.25, 1.0, 1.0));
  EXPECT_NEAR(sd.distance, -0.25, 1e-9);
  EXPECT_NEAR(sd.gradient.x(), 1.0, 1e-12);
  const SurfaceDistance centre = surface_distance(index, Vec3(1.0, 1.0, 1.0));
  EXPECT_NEAR(centre.distance, -0.5, 1e-9);
  EXPECT_EQ(centre.gradient, Vec3::Zero());
}

TEST(Batch, MatchesSingleQueriesOnOneAndTwoThreads) {
  std::mt19937 rng(10);
  SphereIndex index(testing::random_plane_set(rng, 4000, 0.02));
  const std::size_t per_config = 7, configs = 500;
  const std::vector<QuerySphere> bodies = random_bodies(rng, per_config * configs, 2.5);
  for (const int threads : {1, 2}) {
    const BatchOptions options{threads};
    const auto hits = collide_batch(index, bodies, per_config, {}, options);
    const auto clearances = distance_batch(index, bodies, per_config, {}, options);
    ASSERT_EQ(hits.size(), configs);
    ASSERT_EQ(clearances.size(), bodies.size());
    for (std::size_t c = 0; c < configs; ++c) {
      const std::span<const QuerySphere> config(bodies.data() + c * per_config, per_config);
      EXPECT_EQ(hits[c] != 0, collide(index, config));
      const DistanceResult single = distance(index, config);
      for (std::size_t i = 0; i < per_config; ++i) {
        EXPECT_EQ(clearances[c * per_config + i].clearance, single.bodies[i].clearance);
        EXPECT_EQ(clearances[c * per_config + i].witness, single.bodies[i].witness);
      }
    }
  }
  EXPECT_THROW(collide_batch(index, bodies, 0), InputError);
  EXPECT_THROW(collide_batch(index, bodies, 11), InputError);
  // A negative thread count is refused (it used to mean all cores, silently).
  for (const int threads : {-1, -8}) {
    EXPECT_THROW(collide_batch(index, bodies, per_config, {}, BatchOptions{threads}), InputError);
    EXPECT_THROW(distance_batch(index, bodies, per_config, {}, BatchOptions{threads}), InputError);
  }
}

}  // namespace
}  // namespace sphereguard
