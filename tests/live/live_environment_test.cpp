// LiveEnvironment: each added part certified on its own spheres, the combined certificate, and the
// adversarial probe (spherize/safety_probe.hpp) against the exact geometry of an added object.
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"
#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/live/live_environment.hpp"
#include "sphereguard/live/live_queries.hpp"
#include "spherize/safety_probe.hpp"

namespace sphereguard {
namespace {

using namespace testing::probe;

SpherizeOptions paper_options() {
  SpherizeOptions options;
  options.env_radius = kEnvRadius;
  options.robot_radius = kRobotRadius;
  options.safety = kSafety;
  return options;
}

// A bracket found late: a 0.16 x 0.08 x 0.05 m box at a random rotation about `at` (m, W).
Structure bracket(std::mt19937& rng, const Vec3& at) {
  std::normal_distribution<double> g(0.0, 1.0);
  Box box;
  box.name = "bracket";
  box.center = at;
  box.half_extents = Vec3(0.08, 0.04, 0.025);
  box.rotation = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().matrix();
  Structure s;
  s.boxes.push_back(box);
  return s;
}

// Every live sphere of the environment as one set (frame I of the index).
SphereSet live_set(const LiveEnvironment& env) {
  SphereSet out(env.index().radius(), env.index().origin());
  for (const PartId id : env.index().parts()) {
    const SphereSet& s = env.index().part_spheres(id);
    for (std::size_t k = 0; k < s.size(); ++k) out.add(s.center(k));
  }
  return out;
}

// Probes of the added object's exact box against `spheres`: the worst clearance (m) reached before
// the first contact, and how many probes came closer than Ds or reached the surface untouched.
Stats probe_part(const Structure& part, const SphereSet& spheres, std::uint32_t seed) {
  const Solid solid(part);
  const CentreGrid grid(spheres, 0.05);
  const ProbeSet set = make_probes(solid, seed, 0.005, 20000.0, 3, 64);
  return run_all(solid, grid, set.probes, kSafety - 1e-6);
}

void expect_added_part_certified(const Vec3& origin_W, const Vec3& at, std::uint32_t seed) {
  std::mt19937 rng(seed);
  LiveEnvironment env(paper_options(), origin_W);
  Structure bridge = default_bridge_structure();
  for (Box& b : bridge.boxes) b.center += origin_W;
  const PartId cad = env.add_structure("bridge", bridge);
  const double cad_clearance = env.guaranteed_clearance();
  ASSERT_TRUE(env.safe());
  const Structure object = bracket(rng, at + origin_W);
  const PartId added = env.add_structure("bracket", object);
  const LivePart& part = env.part(added);
  // Only the changed region was spherized and certified: the part's own spheres.
  EXPECT_EQ(part.certificate.sphere_count, env.index().part_spheres(added).size());
  EXPECT_EQ(part.certificate.faces.size(), 6u);
  EXPECT_TRUE(part.certificate.safe);
  EXPECT_TRUE(env.safe());
  EXPECT_EQ(env.guaranteed_clearance(),
            std::min(cad_clearance, part.certificate.guaranteed_clearance));
  // The part's promise, probed on its spheres alone and on the whole live set.
  for (const SphereSet& spheres : {env.index().part_spheres(added), live_set(env)}) {
    const Stats stats = probe_part(object, spheres, seed);
    std::cout << "[probe] bracket: " << stats.valid << " valid probes, worst " << 1e3 * stats.worst
              << " mm; certificate " << 1e3 * part.certificate.guaranteed_clearance << " mm\n";
    EXPECT_GT(stats.valid, 2000u);
    EXPECT_EQ(stats.no_contact, 0u) << "a probe reached the bracket untouched";
    EXPECT_EQ(stats.too_close, 0u)
        << "worst " << stats.worst << " m at " << stats.worst_probe.target;
    EXPECT_GE(stats.worst, part.certificate.guaranteed_clearance - 1e-6);
  }
  env.remove(added);  // the bracket is gone
  EXPECT_TRUE(env.safe());
  EXPECT_EQ(env.guaranteed_clearance(), cad_clearance);
  EXPECT_EQ(env.index().size(), env.index().part_spheres(cad).size());
}

TEST(LiveEnvironment, AddedObjectIsCertifiedAndProbed) {
  expect_added_part_certified(Vec3::Zero(), Vec3(0.1, 0.45, 0.8), 1);
}

TEST(LiveEnvironment, AddedObjectIsCertifiedAndProbedAtFarCoordinates) {
  expect_added_part_certified(Vec3(451234.5, 5412345.25, 231.0), Vec3(-0.3, -0.4, 0.7), 2);
}

// Negative control: the same probe finds the hole when every third sphere of the part is dropped.
TEST(LiveEnvironment, ProbeCatchesAThinnedPart) {
  std::mt19937 rng(3);
  LiveEnvironment env(paper_options(), Vec3::Zero());
  const Structure object = bracket(rng, Vec3(0.0, 0.0, 0.8));
  const PartId id = env.add_structure("bracket", object);
  const SphereSet& full = env.index().part_spheres(id);
  SphereSet thinned(full.radius(), full.origin());
  for (std::size_t k = 0; k < full.size(); ++k) {
    if (k % 3 != 1) thinned.add(full.center(k));
  }
  const Stats stats = probe_part(object, thinned, 3);
  EXPECT_GT(stats.too_close + stats.no_contact, 0u);
}

TEST(LiveEnvironment, CertificateMustMatchTheEnvironment) {
  LiveEnvironment env(paper_options(), Vec3::Zero());
  std::mt19937 rng(4);
  SpherizeOptions other = paper_options();
  other.safety = 0.004;
  const SpherizeResult r = spherize(bracket(rng, Vec3::Zero()), other);
  EXPECT_THROW(env.add_certified("other Ds", r.spheres, r.certificate), InputError);
  Structure scanned = bracket(rng, Vec3::Zero());
  scanned.clouds.emplace_back();
  EXPECT_THROW(env.add_structure("scan", scanned), InputError);
  EXPECT_FALSE(env.safe());  // no parts: nothing certified
  EXPECT_THROW(env.remove(0), InputError);
}

}  // namespace
}  // namespace sphereguard
