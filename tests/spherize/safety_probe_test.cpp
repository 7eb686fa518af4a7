// The adversarial test of the safety rule (docs/safety.md), run with the probe of
// spherize/safety_probe.hpp.
#include <chrono>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/mesh_shapes.hpp"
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

TEST(SafetyProbeReference, MeshSolidMatchesTheBoxItTessellates) {
  // The mesh half of the reference (triangle distances, winding-number inside, ray entry) against
  // the box half, on rotated boxes and their 12-triangle meshes, near the origin and at UTM.
  std::mt19937 rng(8);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(-0.4, 0.4), h(0.02, 0.25);
  for (int k = 0; k < 6; ++k) {
    Box box;
    box.center = k % 2 ? Vec3(512345.6, 6012345.7, 45.2) : Vec3(0.1, -0.2, 0.3);
    box.half_extents = Vec3(h(rng), h(rng), h(rng));
    box.rotation =
        Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    Structure as_box, as_mesh;
    as_box.boxes.push_back(box);
    TriangleMesh mesh = testing::box_mesh(Vec3::Zero(), box.half_extents);
    transform_mesh(mesh, box.rotation, box.center, 1.0);
    as_mesh.meshes.push_back({"m", mesh});
    const Solid a(as_box), b(as_mesh);
    ASSERT_TRUE(b.meshes()[0].closed);
    const V c = from(box.center);
    for (int i = 0; i < 200; ++i) {
      const V p = c + V{u(rng), u(rng), u(rng)}, q = c + V{u(rng), u(rng), u(rng)};
      EXPECT_NEAR(a.distance(p), b.distance(p), 1e-9);
      EXPECT_NEAR(a.min_distance_on_segment(p, q - p, 1.0),
                  b.min_distance_on_segment(p, q - p, 1.0), 1e-8);
      if (a.distance(p) > 1e-6) {
        const double ta = a.ray_entry(p, unit(q - p), 0.0), tb = b.ray_entry(p, unit(q - p), 0.0);
        if (ta == kNone) {
          EXPECT_EQ(tb, kNone);
        } else {
          EXPECT_NEAR(ta, tb, 1e-8);
        }
      }
    }
    // Negative control: without two triangles the mesh is open and bounds no solid.
    as_mesh.meshes[0].mesh.triangles.resize(10);
    const Solid open(as_mesh);
    EXPECT_FALSE(open.meshes()[0].closed);
    EXPECT_GT(open.distance(c), 0.5 * box.half_extents.minCoeff());
    EXPECT_EQ(b.distance(c), 0.0);
    // Targets: every corner of the mesh is a vertex target; edges include the face diagonals.
    const ProbeSet set = make_probes(b, 3, 0.05, 500.0, 2, 8);
    EXPECT_EQ(set.targets[kVertex], 8u);
    EXPECT_GT(set.targets[kEdge], 18u);
    EXPECT_GT(set.targets[kFace], 12u);
  }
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
