// What a change breaks, found through the swept index, against the brute-force answer: every
// configuration and segment of the default bridge run re-checked against the updated
// environment. Random boxes added near the arm's motion (random sizes, places, rotations); the
// index must find every broken motion while re-checking only its candidates. Negative control:
// a lookup that ignores the added spheres' radius misses broken motions.
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include <Eigen/Geometry>

#include "sphereguard/core/error.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/path/swept_index.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard {
namespace {

struct Fixture {
  BridgeRun run = run_bridge_job(default_scene(), {});
  std::vector<Eigen::VectorXd> q;
  Fixture() {
    for (const MotionRow& row : run.motion) q.push_back(*row.q);
  }
};
Fixture& fixture() {
  static Fixture f;
  return f;
}

// The spheres of a random box near one of the arm's configurations (its nozzle or wrist), with
// the run's spherize options (Eigen's Random and UnitRandom use std::rand, seeded by the test).
std::vector<Vec3> random_patch(const Fixture& f, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> pick(0, f.q.size() - 1);
  KinematicsData data = make_kinematics_data(f.run.scene.robot.model);
  forward_kinematics(f.run.scene.robot.model, f.q[pick(rng)], data);
  std::vector<Vec3> c;
  sphere_centres(f.run.spheres, data, c);
  const Vec3 near = c[std::uniform_int_distribution<std::size_t>(0, c.size() - 1)(rng)];
  Structure box;
  const Eigen::Quaterniond rotation = Eigen::Quaterniond::UnitRandom();
  box.boxes.push_back({"patch", near + (0.1 + 0.4 * u(rng)) * Vec3::Random().normalized(),
                       Vec3(0.01 + 0.04 * u(rng), 0.01 + 0.04 * u(rng), 0.01 + 0.04 * u(rng)),
                       rotation.toRotationMatrix()});
  SpherizeOptions o;
  o.env_radius = f.run.certificate.env_radius;
  o.robot_radius = f.run.certificate.robot_radius;
  o.safety = f.run.certificate.safety;
  const SphereSet s = spherize(box, o).spheres;
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < s.size(); ++i) out.push_back(s.center(i));
  return out;
}

// The environment with the patch added (a fresh index: the reference environment).
SphereIndex updated_environment(const Fixture& f, const std::vector<Vec3>& patch) {
  const SphereSet& base = f.run.environment.spheres();
  SphereSet all(base.radius(), base.origin());
  for (std::size_t i = 0; i < base.size(); ++i) all.add(base.center(i));
  for (const Vec3& p : patch) all.add(p);
  return SphereIndex(std::move(all));
}

SweptCandidates everything(std::size_t n) {
  SweptCandidates c;
  for (std::size_t k = 0; k < n; ++k) {
    c.configurations.push_back(static_cast<int>(k));
    if (k + 1 < n) c.segments.push_back(static_cast<int>(k));
  }
  return c;
}

TEST(SweptIndex, FindsEveryMotionARandomPatchBreaks) {
  Fixture& f = fixture();
  const SweptIndex swept(f.run.scene.robot.model, f.run.spheres, f.q);
  std::mt19937 rng(21);
  std::srand(21);
  int broken_total = 0, missed_by_control = 0;
  std::size_t candidates_total = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const std::vector<Vec3> patch = random_patch(f, rng);
    const SphereIndex env = updated_environment(f, patch);
    const PoseProblem problem{f.run.scene.robot.model, f.run.spheres, env, {}, {}, 1.0};
    const BrokenMotions truth = recheck_candidates(problem, f.q, everything(f.q.size()));
    const SweptCandidates found = swept.candidates(patch, env.radius());
    const BrokenMotions via_index = recheck_candidates(problem, f.q, found);
    EXPECT_EQ(via_index.configurations, truth.configurations) << "trial " << trial;
    EXPECT_EQ(via_index.segments, truth.segments) << "trial " << trial;
    broken_total += static_cast<int>(truth.configurations.size() + truth.segments.size());
    candidates_total += found.configurations.size() + found.segments.size();
    const BrokenMotions control =
        recheck_candidates(problem, f.q, swept.candidates(patch, 0.0));  // radius ignored
    missed_by_control += control.segments.size() < truth.segments.size() ||
                         control.configurations.size() < truth.configurations.size();
  }
  std::cout << "[swept] " << f.q.size() << " configurations, " << swept.balls() << " balls; "
            << broken_total << " broken motions over 30 patches, " << candidates_total
            << " candidates re-checked (of " << 30 * (2 * f.q.size() - 1) << ")\n";
  EXPECT_GT(broken_total, 10);      // the patches did break motions
  EXPECT_GT(missed_by_control, 0);  // and the negative control misses some
  // Re-checked: the broken ones and few others, far fewer than everything.
  EXPECT_LT(candidates_total, 2 * static_cast<std::size_t>(broken_total) + 300);
  EXPECT_LT(candidates_total, 30 * (2 * f.q.size() - 1) / 2);
}

TEST(SweptIndex, AFarPatchHasNoCandidates) {
  Fixture& f = fixture();
  const SweptIndex swept(f.run.scene.robot.model, f.run.spheres, f.q);
  const SweptCandidates c = swept.candidates({Vec3(5, 5, 5), Vec3(-3, 0, 10)}, 0.02);
  EXPECT_TRUE(c.configurations.empty());
  EXPECT_TRUE(c.segments.empty());
  EXPECT_THROW(SweptIndex(f.run.scene.robot.model, f.run.spheres, f.q, 0.0), InputError);
}

}  // namespace
}  // namespace sphereguard
