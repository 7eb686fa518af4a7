// The velocity controller on the default bridge: it tracks a moved target, its damper rows hold
// to first order against finite differences of the exact clearance, and an intruding sphere is
// kept Ds away (checked by brute force in double precision at every step) while the task is
// resumed once the intruder leaves. Negative control: without the intruder in the controller's
// input, the same run comes closer than Ds.
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "sphereguard/control/velocity_controller.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/spherize/spherize.hpp"
#include "support/bridge_problem.hpp"
#include "support/pose_targets.hpp"
#include "support/random_configuration.hpp"

namespace sphereguard {
namespace {

struct Fixture : testing::BridgeProblem {
  JointDynamicsLimits limits = denso_vm6083_dynamics_limits();
};
Fixture& fixture() {
  static Fixture f;
  return f;
}

constexpr double kDt = 0.001;  // s: a 1 kHz loop

// Robot sphere centres at q in double precision (W, m).
std::vector<Vec3> centres_at(const Fixture& f, const Eigen::VectorXd& q) {
  KinematicsData data = make_kinematics_data(f.robot);
  forward_kinematics(f.robot, q, data);
  std::vector<Vec3> c;
  sphere_centres(f.spheres, data, c);
  return c;
}

// A configuration within the limits whose spheres clear the bridge's spheres by `clear` (m).
Eigen::VectorXd free_q(const Fixture& f, std::mt19937& rng, double clear) {
  for (;;) {
    const Eigen::VectorXd q = testing::random_q(rng, f.robot);
    const std::vector<Vec3> c = centres_at(f, q);
    std::vector<QuerySphere> bodies;
    for (std::size_t i = 0; i < c.size(); ++i)
      bodies.push_back({c[i], f.spheres.spheres[i].radius});
    if (!collide(f.env, bodies, CollideRequest{clear})) return q;
  }
}

TEST(VelocityController, TracksAMovedTargetAndKeepsClear) {
  Fixture& f = fixture();
  PoseWorkspace ws = make_pose_workspace(f.problem);
  std::mt19937 rng(4);
  const ControllerOptions options;
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q = free_q(f, rng, 0.05);
    PoseTarget target = testing::target_reached_at(f.robot, q, ws);
    target.target += Vec3(0.01, -0.01, 0.005);
    double first = -1, last = -1, worst_env = 1;
    for (int k = 0; k < 1000; ++k) {
      const ControlStep s = control_step(f.problem, target, q, {}, f.limits, options, ws);
      ASSERT_EQ(s.qp, QpStatus::kSolved) << "trial " << trial << " step " << k;
      if (k == 0) first = s.task_error;
      last = s.task_error;
      worst_env = std::min(worst_env, s.env_clearance);
      q += kDt * s.qdot;
    }
    EXPECT_LT(last, first / 20) << "trial " << trial;
    EXPECT_GE(worst_env, 0.0) << "trial " << trial;
  }
}

TEST(VelocityController, DamperRowsHoldAgainstFiniteDifferences) {
  // A sphere closing in on one robot sphere at 0.2 m/s while the task asks the arm to stay: the
  // damper must push the arm away. Numerically differentiated along qdot, the exact clearance of
  // every near body (environment witnesses and the mover) is at least its damper's bound.
  Fixture& f = fixture();
  PoseWorkspace ws = make_pose_workspace(f.problem);
  std::mt19937 rng(5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const ControllerOptions options;
  int binding = 0, env_rows = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::VectorXd q = free_q(f, rng, 0.002);
    const PoseTarget target = testing::target_reached_at(f.robot, q, ws);
    const std::vector<Vec3> c0 = centres_at(f, q);
    const std::size_t k = trial % c0.size();
    const Vec3 dir = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
    const MovingSphere mover{c0[k] + (f.spheres.spheres[k].radius + 0.03 + 0.02) * dir, 0.03,
                             -0.2 * dir};
    const ControlStep s = control_step(f.problem, target, q, {mover}, f.limits, options, ws);
    if (s.qp != QpStatus::kSolved) continue;
    const PoseTerms terms = ws.terms;  // the clearances and witnesses at q
    const double h = 1e-7;
    const std::vector<Vec3> c1 = centres_at(f, q + h * s.qdot);
    const auto bound = [&](double d, double d_s, double d_i) {
      return -options.damper_speed * (d - d_s) / (d_i - d_s);
    };
    for (std::size_t i = 0; i < c0.size(); ++i) {
      const SphereClearance& c = terms.clearances[i];
      if (!c.beyond_cutoff && c.clearance < options.env_influence) {
        const Vec3 e = f.env.spheres().center(static_cast<std::size_t>(c.witness));
        const double rate = ((c1[i] - e).norm() - (c0[i] - e).norm()) / h;
        EXPECT_GE(rate, bound(c.clearance, options.env_margin, options.env_influence) - 1e-5)
            << trial << " " << i;
        ++env_rows;
      }
      const double d = (c0[i] - mover.center).norm() - f.spheres.spheres[i].radius - mover.radius;
      if (d >= options.influence) continue;
      // The mover's own motion over h adds -|v| . n: the clearance rate of the pair.
      const Vec3 n = (c0[i] - mover.center).normalized();
      const double rate = ((c1[i] - mover.center).norm() - (c0[i] - mover.center).norm()) / h -
                          n.dot(mover.velocity);
      const double b = bound(d, options.safety, options.influence);
      EXPECT_GE(rate, b - 1e-5) << trial << " " << i;
      binding += std::abs(rate - b) < 1e-5;
    }
  }
  EXPECT_GE(binding, 20);  // the dampers that must bind did, exactly
  EXPECT_GT(env_rows, 0);  // and environment rows were checked too
}

// Runs the intruder scenario; returns the smallest exact clearance of any robot sphere to the
// intruder (m) and the task error at the end. `tell_controller`: the controller sees it.
std::pair<double, double> run_intruder(const Fixture& f, bool tell_controller) {
  PoseWorkspace ws = make_pose_workspace(f.problem);
  std::mt19937 rng(6);
  Eigen::VectorXd q = free_q(f, rng, 0.15);
  const PoseTarget target = testing::target_reached_at(f.robot, q, ws);
  const ControllerOptions options;
  const std::vector<Vec3> c0 = centres_at(f, q);
  const Vec3 nozzle = c0[3];  // the paper's nozzle sphere
  const Vec3 start = nozzle + Vec3(0.35, 0.0, 0.0);
  double worst = 1.0, task = 0.0;
  for (int k = 0; k < 6000; ++k) {
    // In for 2.5 s at 0.12 m/s to 0.05 m from the nozzle's centre, back out for 2.5 s, then rest.
    const double t = k * kDt, in = std::min(t, 2.5), out = std::clamp(t - 2.5, 0.0, 2.5);
    const Vec3 v = t < 2.5 ? Vec3(-0.12, 0, 0) : t < 5.0 ? Vec3(0.12, 0, 0) : Vec3::Zero();
    const MovingSphere intruder{start + Vec3(-0.12 * (in - out), 0, 0), 0.05, v};
    const ControlStep s = control_step(
        f.problem, target, q, tell_controller ? std::vector{intruder} : std::vector<MovingSphere>{},
        f.limits, options, ws);
    q += kDt * s.qdot;
    const std::vector<Vec3> c = centres_at(f, q);
    for (std::size_t i = 0; i < c.size(); ++i) {
      worst = std::min(
          worst, (c[i] - intruder.center).norm() - f.spheres.spheres[i].radius - intruder.radius);
    }
    task = s.task_error;
  }
  return {worst, task};
}

TEST(VelocityController, KeepsAnIntruderDsAwayAndReturnsToTheTask) {
  const auto [worst, task] = run_intruder(fixture(), true);
  std::cout << "[control] intruder: closest " << 1e3 * worst << " mm, task error at the end "
            << task << "\n";
  EXPECT_GE(worst, 0.006) << "the arm came " << worst << " m from the intruder";
  EXPECT_LT(task, 1e-3);  // back on the task once the intruder left
}

TEST(VelocityController, WithoutTheIntruderInItsInputTheArmIsHit) {
  // Negative control of the scenario and its check.
  const auto [worst, task] = run_intruder(fixture(), false);
  std::cout << "[control] intruder unseen: closest " << 1e3 * worst << " mm\n";
  EXPECT_LT(worst, 0.006);
}

TEST(VelocityController, RefusesInputsThatDoNotFit) {
  Fixture& f = fixture();
  PoseWorkspace ws = make_pose_workspace(f.problem);
  const PoseTarget target;
  EXPECT_THROW(control_step(f.problem, target, Eigen::VectorXd::Zero(5), {}, f.limits, {}, ws),
               InputError);
  ControllerOptions bad;
  bad.influence = 0.005;  // below the safety distance
  EXPECT_THROW(control_step(f.problem, target, Eigen::VectorXd::Zero(6), {}, f.limits, bad, ws),
               InputError);
}

}  // namespace
}  // namespace sphereguard
