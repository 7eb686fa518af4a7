// The adversarial test of the safety rule (docs/safety.md), run with the probe of
// spherize/safety_probe.hpp.
#include <chrono>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/spherize/spherize.hpp"
#include "spherize/mesh_test_shapes.hpp"
#include "spherize/safety_probe.hpp"

namespace sphereguard {
namespace {

using namespace testing::probe;

// ---- the references themselves -----------------------------------------------------------------

TEST(SafetyProbeReference, GridFirstContactMatchesBruteForce) {
  const Solid solid(default_bridge_structure());
  const SpherizeResult hex = bridge_set(Layout::kHex, 0.0);
  const CentreGrid grid(hex.spheres, 0.05);
  const ProbeSet set = make_probes(solid, 11, 0.1, 200.0, 2, 8);
  const std::vector<Probe> sample = every_nth(set.probes, 13);
  ASSERT_GT(sample.size(), 900u);
  std::size_t contacts = 0;
  for (const Probe& p : sample) {
    const V p0 = p.target + p.length * p.dir, d = (-p.length) * p.dir;
    const double brute = grid.first_contact_brute(p0, d, kRho);
    ASSERT_EQ(grid.first_contact(p0, d, kRho), brute) << "target " << p.target;
    contacts += brute <= 1.0;
  }
  EXPECT_EQ(contacts, sample.size());
}

TEST(SafetyProbeReference, SegmentDistanceMatchesDenseSampling) {
  const Solid solid(default_bridge_structure());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(-1.3, 1.3), y(-1.5, 1.5), z(0.2, 1.6);
  for (int k = 0; k < 300; ++k) {
    const V p0{x(rng), y(rng), z(rng)}, p1{x(rng), y(rng), z(rng)};
    const double golden = solid.min_distance_on_segment(p0, p1 - p0, 1.0);
    double sampled = kNone;
    for (int i = 0; i <= 4000; ++i)
      sampled = std::min(sampled, solid.distance(p0 + (i / 4000.0) * (p1 - p0)));
    EXPECT_LE(golden, sampled + 1e-12);
    // Sampling step <= 4.2 m / 4000 and the distance is 1-Lipschitz.
    EXPECT_GE(golden, sampled - norm(p1 - p0) / 4000.0 - 1e-12);
  }
  // A few exact values: the deck's top face from above, and a segment through the web.
  EXPECT_NEAR(solid.min_distance_on_segment({0, 0, 1.6}, {0, 0, -0.2}, 1.0), 0.1, 1e-12);
  EXPECT_NEAR(solid.min_distance_on_segment({0, 0, 1.6}, {0, 0, -0.2}, 0.5), 0.2, 1e-12);
  EXPECT_EQ(solid.min_distance_on_segment({0, 0.5, 0.8}, {0, 0.4, 0}, 1.0), 0.0);
  EXPECT_NEAR(solid.ray_entry({0, 0, 0.8}, {0, 1, 0}, 0.0), 0.694, 1e-12);
  EXPECT_EQ(solid.ray_entry({0, 0, 1.31}, {0, 0, 1}, 0.0), kNone);
}

// ---- the rule ----------------------------------------------------------------------------------

TEST(SafetyProbe, HexSetKeepsEveryProbeAtLeastDsAway) {
  const auto start = std::chrono::steady_clock::now();
  const Solid solid(default_bridge_structure());
  const SpherizeResult hex = bridge_set(Layout::kHex, 0.0);
  ASSERT_TRUE(hex.certificate.safe);
  const CentreGrid grid(hex.spheres, 0.05);
  const ProbeSet set = make_probes(solid, 1, 0.02, 3000.0, 3, 64);
  EXPECT_EQ(set.targets[kVertex], 56u);  // every box corner of the bridge is on the surface

  const double min_allowed = kSafety - 1e-6;
  const Stats stats = run_all(solid, grid, set.probes, min_allowed);
  const Stats refined = refine(solid, grid, set.probes, stats.outcomes, 48, 150, min_allowed);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report("hex (default)", set, stats, refined, seconds, hex.certificate.guaranteed_clearance);
  const double worst = std::min(stats.worst, refined.worst);
  RecordProperty("hex_worst_clearance_um", int(std::lround(1e6 * worst)));
  RecordProperty("hex_probes", int(stats.run + refined.run));

  // Probes whose start already touches a sphere say nothing and are dropped; most do not.
  EXPECT_GE(stats.valid_targets, 100000u);
  EXPECT_GE(stats.valid_kind[kFace], 150000u);
  EXPECT_GE(stats.valid_kind[kEdge], 20000u);
  EXPECT_GE(stats.valid_kind[kVertex], 1000u);
  EXPECT_EQ(stats.no_contact, 0u) << "a probe reached the surface untouched";
  EXPECT_EQ(refined.no_contact, 0u) << "a probe reached the surface untouched";
  EXPECT_EQ(stats.too_close, 0u) << "worst " << stats.worst << " m at " << stats.worst_probe.target
                                 << " dir " << stats.worst_probe.dir;
  EXPECT_EQ(refined.too_close, 0u)
      << "worst " << refined.worst << " m at " << refined.worst_probe.target;
  EXPECT_GE(worst, kSafety - 1e-6);
  // The certificate's clearance is a true lower bound, and the probe gets close to it: the test
  // finds the worst case (a deep hole of the worst face) rather than passing vacuously.
  EXPECT_GE(worst, hex.certificate.guaranteed_clearance - 1e-6);
  EXPECT_LE(worst, hex.certificate.guaranteed_clearance + 0.5e-3);
}

TEST(SafetyProbe, SlightlyTooWideHexSpacingIsCaught) {
  // Hex at 0.075 m instead of 0.0692 m: covering radius 0.0433 m > s, the certificate proves only
  // about 3 mm. The probe must find a path below Ds, and no deeper than the certificate says.
  const auto start = std::chrono::steady_clock::now();
  const Solid solid(default_bridge_structure());
  const SpherizeResult wide = bridge_set(Layout::kHex, 0.075);
  ASSERT_FALSE(wide.certificate.safe);
  ASSERT_GT(wide.certificate.guaranteed_clearance, 0.0);
  const CentreGrid grid(wide.spheres, 0.05);
  const ProbeSet set = make_probes(solid, 3, 0.03, 0.0, 1, 4);
  const Stats stats = run_all(solid, grid, set.probes, kSafety - 1e-6);
  const Stats refined = refine(solid, grid, set.probes, stats.outcomes, 16, 150, kSafety - 1e-6);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report("hex at 0.075 m", set, stats, refined, seconds, wide.certificate.guaranteed_clearance);
  const double worst = std::min(stats.worst, refined.worst);
  EXPECT_LT(worst, kSafety);
  EXPECT_GT(stats.too_close + refined.too_close, 0u);
  EXPECT_EQ(stats.no_contact, 0u);
  EXPECT_GE(worst, wide.certificate.guaranteed_clearance - 1e-6);
  EXPECT_LE(worst, wide.certificate.guaranteed_clearance + 0.5e-3);
}

TEST(SafetyProbe, PaperSquareGridAt8cmIsPenetrated) {
  // The regression test of the paper's flaw: the square grid at d = 0.08 m.
  const auto start = std::chrono::steady_clock::now();
  const Solid solid(default_bridge_structure());
  const SpherizeResult paper = bridge_set(Layout::kSquare, 0.08);
  ASSERT_FALSE(paper.certificate.safe);
  const CentreGrid grid(paper.spheres, 0.05);
  const ProbeSet set = make_probes(solid, 2, 0.02, 200.0, 1, 16);
  const Stats stats = run_all(solid, grid, set.probes, 0.0);
  const Stats refined = refine(solid, grid, set.probes, stats.outcomes, 8, 100, 0.0);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report("square at 0.08 m (paper)", set, stats, refined, seconds,
         paper.certificate.guaranteed_clearance);
  const double worst = std::min(stats.worst, refined.worst);
  RecordProperty("paper_worst_clearance_um", int(std::lround(1e6 * worst)));

  // Penetration, about 14 mm where the grid fits 0.08 exactly (the 2.0 x 2.4 m deck faces).
  EXPECT_GT(stats.too_close, 0u);
  EXPECT_LT(worst, 0.0);
  EXPECT_NEAR(worst, -0.01407, 0.5e-3);
  // Still, a probe stays 0.0299 m above the surface: it never reaches it untouched, and the
  // certificate's (negative) clearance bounds the penetration.
  EXPECT_EQ(stats.no_contact, 0u);
  EXPECT_GE(worst, paper.certificate.guaranteed_clearance - 1e-6);
}

TEST(SafetyProbe, MeshBeamsSetKeepsEveryProbeAtLeastDsAway) {
  // The same probe against the bridge whose two beams are triangle meshes (the STL written by
  // scripts/make_example_mesh.py): the exact solid is still the union of the boxes.
  const auto start = std::chrono::steady_clock::now();
  const Solid solid(default_bridge_structure());
  SpherizeOptions options;
  options.env_radius = kEnvRadius;
  options.robot_radius = kRobotRadius;
  options.safety = kSafety;
  const SpherizeResult mesh = spherize(testing::bridge_with_mesh_beams(true), options);
  ASSERT_TRUE(mesh.certificate.safe);
  const CentreGrid grid(mesh.spheres, 0.05);
  const ProbeSet set = make_probes(solid, 5, 0.03, 800.0, 2, 24);
  const double min_allowed = kSafety - 1e-6;
  const Stats stats = run_all(solid, grid, set.probes, min_allowed);
  const Stats refined = refine(solid, grid, set.probes, stats.outcomes, 24, 120, min_allowed);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report("hex, mesh beams", set, stats, refined, seconds, mesh.certificate.guaranteed_clearance);
  const double worst = std::min(stats.worst, refined.worst);
  EXPECT_GE(stats.valid_kind[kFace], 20000u);
  EXPECT_GE(stats.valid_kind[kEdge], 2000u);
  EXPECT_EQ(stats.no_contact + refined.no_contact, 0u) << "a probe reached the surface untouched";
  EXPECT_EQ(stats.too_close + refined.too_close, 0u)
      << "worst " << worst << " m at " << stats.worst_probe.target;
  EXPECT_GE(worst, mesh.certificate.guaranteed_clearance - 1e-6);
  EXPECT_LE(worst, mesh.certificate.guaranteed_clearance + 0.5e-3);
}

}  // namespace
}  // namespace sphereguard
