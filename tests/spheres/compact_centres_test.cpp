// Compact centres (GridOptions::compact_centres): the stored error bound holds for every encoded
// lane; on every instruction set collide and distance of an index with compact centres give the
// answers of the same index without them (hence of brute force), on randomized scenes far from the
// origin, with probes exactly at, just inside and just outside the contact distance, and after
// burials; and a negative control: the decoded centres alone misjudge such probes.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "simd/kernels.hpp"
#include "sphereguard/query/query_types.hpp"
#include "sphereguard/spheres/sphere_index.hpp"
#include "support/brute_force.hpp"

namespace sphereguard {
namespace {

using internal::Kernels;

std::vector<const Kernels*> available() {
  std::vector<const Kernels*> out;
  for (internal::Isa isa : internal::kAllIsas) {
    if (const Kernels* k = internal::kernels_for(isa)) out.push_back(k);
  }
  return out;
}

// A random scene, rotated, at a random offset up to 5 km from the world origin (stored about an
// origin 0 to 30 m away, so that the local coordinates reach tens of metres).
SphereSet random_scene(std::mt19937& rng, int trial) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double radius = std::uniform_real_distribution<double>(0.003, 0.05)(rng);
  const std::size_t n = 500 + static_cast<std::size_t>(trial) * 377;
  const SphereSet local = trial % 2 == 0 ? testing::random_cube_set(rng, n, radius, 2.0)
                                         : testing::random_plane_set(rng, n, radius);
  const Eigen::Quaterniond turn = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
  const Vec3 far =
      trial % 3 == 0 ? Vec3(Vec3::Zero()) : Vec3(5000.0 * Vec3(u(rng), u(rng), u(rng)));
  const Vec3 origin = far + (trial % 3) * 10.0 * Vec3(u(rng), u(rng), u(rng));
  SphereSet out(radius, origin);
  for (std::size_t j = 0; j < local.size(); ++j) out.add(far + turn * local.center(j));
  return out;
}

SphereIndex build(const SphereSet& s, bool compact) {
  GridOptions grid;
  grid.compact_centres = compact;
  return SphereIndex(s, grid);
}

// Probes of random radii at a random sphere's contact distance along a random direction, moved by
// one of: 0, +-1 nm, +-the block's compact error, +-1 um, +-1 mm (and some anywhere around).
std::vector<QuerySphere> contact_probes(std::mt19937& rng, const SphereIndex& index,
                                        std::size_t n) {
  const SphereSet& s = index.spheres();
  std::uniform_int_distribution<std::size_t> pick(0, s.size() - 1);
  std::uniform_real_distribution<double> radius(0.0, 0.1), u(-1.5, 1.5);
  std::normal_distribution<double> g(0.0, 1.0);
  const double steps[] = {0.0, 1e-9, -1e-9, 1e-6, -1e-6, 1e-3, -1e-3, 0.0, 0.0};
  std::vector<QuerySphere> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = pick(rng);
    out[i].radius = i % 5 == 0 ? 0.0 : radius(rng);
    const Vec3 dir = Vec3(g(rng), g(rng), g(rng)).normalized();
    double step = steps[i % 9];
    if (i % 9 >= 7 && !index.compact().empty() && j / 8 < s.size() / 8) {
      const CompactBlock& b = index.compact().blocks()[j / 8];
      step = (i % 9 == 7 ? 1.0 : -1.0) * index.compact().error(b);
    }
    const Vec3 around(u(rng), u(rng), u(rng));
    out[i].center =
        s.center(j) + (i % 11 == 10 ? around : Vec3((out[i].radius + s.radius() + step) * dir));
  }
  return out;
}

TEST(CompactCentres, EveryEncodedLaneIsWithinTheStoredErrorOfItsFloatCentre) {
  std::mt19937 rng(51);
  for (int trial = 0; trial < 8; ++trial) {
    const SphereIndex index = build(random_scene(rng, trial), true);
    const SphereSet& s = index.spheres();
    const CompactCentres& c = index.compact();
    ASSERT_FALSE(c.empty());
    EXPECT_LT(c.kappa(), 1.5f);  // the error is about sqrt(3) / 2 units
    std::size_t encoded = 0;
    for (std::size_t b = 0; b < s.size() / 8; ++b) {
      const CompactBlock& block = c.blocks()[b];
      ASSERT_GT(block.scale, 0.0f) << b;
      ++encoded;
      for (int l = 0; l < 8; ++l) {
        double plain = 0.0, fused = 0.0;
        for (int a = 0; a < 3; ++a) {
          const float x = (a == 0 ? s.x() : a == 1 ? s.y() : s.z())[8 * b + l];
          const float q = static_cast<float>(block.q[a][l]);
          plain += std::pow(static_cast<double>(block.corner[a] + q * block.scale) - x, 2);
          fused += std::pow(static_cast<double>(std::fma(q, block.scale, block.corner[a])) - x, 2);
        }
        EXPECT_LE(std::sqrt(plain), c.error(block)) << trial << " " << b;
        EXPECT_LE(std::sqrt(fused), c.error(block)) << trial << " " << b;
      }
    }
    if (s.size() % 8 != 0) EXPECT_LT(c.blocks()[s.size() / 8].scale, 0.0f);
    EXPECT_EQ(encoded, s.size() / 8);
    EXPECT_EQ(index.memory_bytes(), build(s, false).memory_bytes() + c.memory_bytes());
  }
}

// collide and distance of `compact` and `plain` (the same set and grid) agree on every instruction
// set, and agree with brute force. The number of collisions among the probes.
int expect_same_answers(const SphereIndex& compact, const SphereIndex& plain,
                        const std::vector<QuerySphere>& probes, const std::string& where) {
  int hits = 0;
  const CollideRequest collide{0.0, 1e-7};
  const DistanceRequest distance{0.3};
  for (const Kernels* k : available()) {
    const std::string at = where + " " + std::string(internal::isa_name(k->isa));
    std::vector<SphereClearance> a(probes.size()), b(probes.size());
    k->distance_bodies(compact, probes, distance, a);
    k->distance_bodies(plain, probes, distance, b);
    for (std::size_t i = 0; i < probes.size(); ++i) {
      const std::span<const QuerySphere> one(&probes[i], 1);
      const bool hit = k->collide_bodies(compact, one, collide);
      EXPECT_EQ(hit, k->collide_bodies(plain, one, collide)) << at << " probe " << i;
      double brute = INFINITY;  // over the live spheres
      for (std::size_t j = 0; j < plain.spheres().size(); ++j) {
        if (plain.spheres().buried(j)) continue;
        brute = std::min(brute, (probes[i].center - plain.spheres().center(j)).norm() -
                                    probes[i].radius - plain.spheres().radius());
      }
      if (brute < 0.0) EXPECT_TRUE(hit) << at << " probe " << i << " overlaps by " << -brute;
      hits += hit;
      EXPECT_EQ(a[i].clearance, b[i].clearance) << at << " probe " << i;
      EXPECT_EQ(a[i].beyond_cutoff, b[i].beyond_cutoff) << at << " probe " << i;
      if (a[i].witness != b[i].witness) {  // only a tie (equal float distances) may differ
        EXPECT_EQ(a[i].clearance, b[i].clearance) << at << " probe " << i;
      }
    }
    // Lists of 5 bodies, as a robot's.
    for (std::size_t i = 0; i + 5 <= probes.size(); i += 5) {
      const std::span<const QuerySphere> five(&probes[i], 5);
      EXPECT_EQ(k->collide_bodies(compact, five, collide), k->collide_bodies(plain, five, collide))
          << at << " list " << i;
    }
  }
  return hits;
}

TEST(CompactCentres, CollideAndDistanceMatchTheFloatCentresOnAnyIsaAtTheContactDistance) {
  std::mt19937 rng(52);
  int hits = 0, probes_total = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const SphereSet s = random_scene(rng, trial);
    const SphereIndex compact = build(s, true), plain = build(s, false);
    ASSERT_EQ(compact.grid().cell_count(), plain.grid().cell_count());
    const std::vector<QuerySphere> probes = contact_probes(rng, compact, 900);
    hits += expect_same_answers(compact, plain, probes, "trial " + std::to_string(trial));
    probes_total += static_cast<int>(probes.size() * available().size());
  }
  EXPECT_GT(hits, probes_total / 5);  // both answers are exercised
  EXPECT_LT(hits, probes_total * 4 / 5);
}

TEST(CompactCentres, BuriedSpheresAreNeverFound) {
  std::mt19937 rng(53);
  for (int trial = 1; trial < 5; ++trial) {
    const SphereSet s = random_scene(rng, trial);
    SphereIndex compact = build(s, true), plain = build(s, false);
    // Probes at the contact distance of spheres buried or not.
    const std::vector<QuerySphere> probes = contact_probes(rng, compact, 400);
    std::vector<std::uint32_t> gone;
    for (std::uint32_t i = 0; i < compact.spheres().size(); i += 61) gone.push_back(i);
    compact.bury(gone);
    plain.bury(gone);
    expect_same_answers(compact, plain, probes, "buried trial " + std::to_string(trial));
  }
}

// Negative control: without the band, the decoded centres misjudge probes at the contact distance
// (so the probes can see a missing band), while the band answers as the float centres do.
TEST(CompactCentres, NegativeControlTheDecodedCentresAloneMisjudgeContactProbes) {
  std::mt19937 rng(54);
  const SphereIndex index = build(random_scene(rng, 2), true);
  const SphereSet& s = index.spheres();
  const CompactCentres& c = index.compact();
  int wrong = 0;
  std::uniform_int_distribution<std::size_t> pick(0, s.size() / 8 * 8 - 1);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const std::size_t j = pick(rng);
    const CompactBlock& b = c.blocks()[j / 8];
    const Vec3 stored(s.x()[j], s.y()[j], s.z()[j]);
    Vec3 decoded;
    for (int a = 0; a < 3; ++a)
      decoded[a] = std::fma(static_cast<float>(b.q[a][j % 8]), b.scale, b.corner[a]);
    const double reach = 0.05;
    const Vec3 p = stored + reach * (1.0 - 1e-7) * Vec3(g(rng), g(rng), g(rng)).normalized();
    wrong += (p - stored).norm() < reach && (p - decoded).norm() >= reach;
  }
  EXPECT_GT(wrong, 100);
}

}  // namespace
}  // namespace sphereguard
