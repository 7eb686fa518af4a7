// Sphere sets far from the world origin (a georeferenced bridge: UTM x ~ 5e5 m, y ~ 6e6 m). The set
// stores float offsets from its own origin, so a translated scene must give the same spheres, the
// same certificate and the same query answers as at the origin, and the adversarial probe must
// keep its Ds there. Negative controls: the same probe on a set forced to origin 0 at 1e5 m (float
// world centres), and with Ds raised above the certificate.
#include <cmath>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/io/scene_json.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/spherize/spherize.hpp"
#include "spherize/cloud_merge.hpp"
#include "spherize/safety_probe.hpp"
#include "support/brute_force.hpp"

namespace sphereguard {
namespace {

using namespace testing::probe;

const Vec3 kUtm(512345.6, 6012345.7, 45.2);

Structure translated(Structure s, const Vec3& by) {
  for (Box& box : s.boxes) box.center += by;
  for (MeshSolid& mesh : s.meshes) transform_mesh(mesh.mesh, Mat3::Identity(), by, 1.0);
  for (PointCloudSolid& cloud : s.clouds) cloud.origin_W += by;  // the same float offsets
  return s;
}

// A scanned web face, 1.0 x 0.5 m on a 5 mm grid with 0.3 mm noise, in front of a CAD plate (its
// points lie on the plate or off it by a refurbishment step). The set's origin is not the cloud's
// in either run, and the cloud's offsets from it stay below 1 m in both, so the rounding bound of
// moving the cloud's centres into the set's frame is the same in both runs.
const Vec3 kPlate(1.2, 0.4, 0.3);
Structure scanned_plate() {
  Structure s;
  Box plate;
  plate.name = "plate";
  plate.center = kPlate;
  plate.half_extents = Vec3(0.55, 0.006, 0.30);
  s.boxes.push_back(plate);
  PointCloudSolid cloud;
  cloud.name = "scan";
  cloud.noise = 0.0003;
  std::mt19937 rng(17);
  std::normal_distribution<double> noise(0.0, cloud.noise);
  for (double x = -0.5; x <= 0.5; x += 0.005) {
    for (double z = -0.25; z <= 0.25; z += 0.005) {
      const double y = x > 0.3 ? -0.03 : -0.006;  // 24 mm proud of the CAD beyond x = 0.3
      cloud.points.emplace_back(static_cast<float>(kPlate.x() + x + noise(rng)),
                                static_cast<float>(kPlate.y() + y + noise(rng)),
                                static_cast<float>(kPlate.z() + z + noise(rng)));
    }
  }
  s.clouds.push_back(std::move(cloud));
  return s;
}

// Random query bodies around the spheres of `set` (within 0.15 m of a centre), in W.
std::vector<QuerySphere> bodies_near(const SphereSet& set, std::mt19937& rng, std::size_t n) {
  std::uniform_int_distribution<std::size_t> pick(0, set.size() - 1);
  std::uniform_real_distribution<double> u(-0.15, 0.15), radius(0.0, 0.1);
  std::vector<QuerySphere> bodies(n);
  for (QuerySphere& b : bodies) {
    b.center = set.center(pick(rng)) + Vec3(u(rng), u(rng), u(rng));
    b.radius = rng() % 4 == 0 ? 0.0 : radius(rng);
  }
  return bodies;
}

// The translated structure gives the same spheres (relative to the translation), the same
// certificate and the same query answers as the original one.
void expect_translation_invariant(const Structure& structure, const SpherizeOptions& options) {
  const SpherizeResult here = spherize(structure, options);
  for (const PointCloudSolid& cloud : structure.clouds)
    ASSERT_NE(cloud.origin_W, here.spheres.origin());
  const SpherizeResult far = spherize(translated(structure, kUtm), options);
  EXPECT_LT((far.spheres.origin() - kUtm).cwiseAbs().maxCoeff(), 1e3);  // origin near the set
  ASSERT_EQ(far.spheres.size(), here.spheres.size());
  ASSERT_EQ(far.certificate.sphere_count, here.certificate.sphere_count);
  double worst = 0.0;
  for (std::size_t i = 0; i < here.spheres.size(); ++i) {
    worst = std::max(worst, (far.spheres.center(i) - kUtm - here.spheres.center(i)).norm());
  }
  EXPECT_LE(worst, 1e-6);
  EXPECT_NEAR(far.certificate.guaranteed_clearance, here.certificate.guaranteed_clearance, 1e-6);
  EXPECT_EQ(far.certificate.safe, here.certificate.safe);
  EXPECT_TRUE(here.certificate.safe);

  const SphereIndex index_here(here.spheres), index_far(far.spheres);
  std::mt19937 rng(3);
  std::vector<QuerySphere> bodies = bodies_near(here.spheres, rng, 2000);
  std::vector<QuerySphere> moved = bodies;
  for (QuerySphere& b : moved) b.center += kUtm;
  const DistanceResult d_here = distance(index_here, bodies), d_far = distance(index_far, moved);
  std::size_t collisions = 0;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    ASSERT_EQ(d_far.bodies[i].beyond_cutoff, d_here.bodies[i].beyond_cutoff) << "body " << i;
    EXPECT_NEAR(d_far.bodies[i].clearance, d_here.bodies[i].clearance, 1e-6) << "body " << i;
    const double c = testing::brute_clearance(here.spheres, bodies[i]);
    const bool hit_here = collide(index_here, std::span(&bodies[i], 1));
    const bool hit_far = collide(index_far, std::span(&moved[i], 1));
    collisions += hit_far;
    if (std::abs(c) > 1e-5) {
      EXPECT_EQ(hit_far, hit_here) << "body " << i << " clearance " << c;
    }
  }
  EXPECT_GT(collisions, 100u);
  EXPECT_LT(collisions, bodies.size() - 100u);
}

TEST(FarCoordinates, BridgeIsTranslationInvariant) {
  expect_translation_invariant(default_bridge_structure(), SpherizeOptions{});
}

TEST(FarCoordinates, ScannedCloudIsTranslationInvariant) {
  expect_translation_invariant(scanned_plate(), SpherizeOptions{});
}

TEST(FarCoordinates, SphereCsvGivesBackTheStoredCentresExactly) {
  const SpherizeResult far = spherize(translated(default_bridge_structure(), kUtm), {});
  std::istringstream csv(spheres_to_csv(far.spheres));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "x,y,z,r");
  std::size_t i = 0;
  for (; std::getline(csv, line); ++i) {
    ASSERT_LT(i, far.spheres.size());
    const char* at = line.c_str();
    char* end = nullptr;
    Vec3 c;
    for (int k = 0; k < 3; ++k, at = end + 1) c[k] = std::strtod(at, &end);
    ASSERT_EQ(c, far.spheres.center(i)) << "row " << i + 1 << ": " << line;  // bit for bit
    EXPECT_EQ(std::strtod(at, nullptr), far.spheres.radius());
  }
  EXPECT_EQ(i, far.spheres.size());
}

// ---- the probe on a cube mesh far from the origin ---------------------------------------------

constexpr double kHalf = 0.2;  // m: half the cube's side

// A closed cube mesh (12 triangles, outward normals) of half side kHalf centred at c.
TriangleMesh cube_mesh(const Vec3& c) {
  TriangleMesh mesh;
  for (int k = 0; k < 8; ++k) {
    mesh.vertices.push_back(c + kHalf * Vec3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1));
  }
  // Faces as corner quadruples, counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])});
    mesh.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[2]), std::uint32_t(q[3])});
  }
  return mesh;
}

Structure cube_structure(const Vec3& c) {
  Structure s;
  s.meshes.push_back({"cube", cube_mesh(c)});
  return s;
}

// The exact solid of the cube, as a box for the probe.
Solid cube_solid(const Vec3& c) {
  Structure s;
  Box box;
  box.name = "cube";
  box.center = c;
  box.half_extents = Vec3::Constant(kHalf);
  s.boxes.push_back(box);
  return Solid(s);
}

SpherizeOptions probe_options() {
  SpherizeOptions options;
  options.env_radius = kEnvRadius;
  options.robot_radius = kRobotRadius;
  options.safety = kSafety;
  return options;
}

// Probe statistics of `set` against the cube at c, min_allowed the clearance a probe must keep.
Stats probe_cube(const Vec3& c, const SpherizeResult& set, double min_allowed) {
  const Solid solid = cube_solid(c);
  const CentreGrid grid(set.spheres, 0.05);
  const ProbeSet probes = make_probes(solid, 7, 0.01, 2000.0, 2, 32);
  Stats stats = run_all(solid, grid, probes.probes, min_allowed);
  const Stats refined = refine(solid, grid, probes.probes, stats.outcomes, 16, 100, min_allowed);
  report("cube", probes, stats, refined, 0.0, set.certificate.guaranteed_clearance);
  stats.too_close += refined.too_close;
  stats.no_contact += refined.no_contact;
  stats.worst = std::min(stats.worst, refined.worst);
  return stats;
}

TEST(FarCoordinates, CubeMeshKeepsDsFarFromTheOrigin) {
  for (const Vec3& c : {Vec3(0.3, -0.2, 0.1), Vec3(1e5, 1e5, 0.0), kUtm}) {
    SCOPED_TRACE(c.transpose());
    const SpherizeResult set = spherize(cube_structure(c), probe_options());
    ASSERT_TRUE(set.certificate.safe) << set.certificate.guaranteed_clearance;
    const Stats stats = probe_cube(c, set, kSafety - 1e-6);
    EXPECT_GE(stats.valid, 10000u);
    EXPECT_EQ(stats.no_contact, 0u) << "a probe reached the surface untouched";
    EXPECT_EQ(stats.too_close, 0u) << "worst " << stats.worst;
    EXPECT_GE(stats.worst, set.certificate.guaranteed_clearance - 1e-6);
  }
}

TEST(FarCoordinates, ProbeCatchesFloatWorldCentresAndAnOverclaimedDs) {
  // Negative control 1: the old storage, float world centres (the index frame forced to origin 0)
  // at UTM coordinates, where a float step is 0.03 m in x and 0.5 m in y: probes get closer than
  // Ds or reach the surface untouched.
  const SpherizeResult world =
      internal::spherize_cad(cube_structure(kUtm), probe_options(), Vec3::Zero());
  const Stats old = probe_cube(kUtm, world, kSafety - 1e-6);
  EXPECT_GT(old.too_close + old.no_contact, 0u) << "worst " << old.worst;
  EXPECT_LT(old.worst, kSafety);
  // Negative control 2: the right storage at UTM coordinates, but demanding 0.5 mm more than the
  // certificate proves: the probe finds a path that close.
  const SpherizeResult far = spherize(cube_structure(kUtm), probe_options());
  const Stats over = probe_cube(kUtm, far, far.certificate.guaranteed_clearance + 0.5e-3);
  EXPECT_GT(over.too_close, 0u) << "worst " << over.worst;
}

}  // namespace
}  // namespace sphereguard
