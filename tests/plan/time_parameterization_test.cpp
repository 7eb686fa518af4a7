// Time parameterisation: dense sampling of the timed path against the velocity and acceleration
// limits (with finite differences as an independent estimate), the analytic durations of single
// segments, a negative control with the time stamps scaled down, and bad inputs.
#include "sphereguard/plan/time_parameterization.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "plan/plan_fixtures.hpp"
#include "sphereguard/core/error.hpp"

namespace sphereguard {
namespace {

// The largest |qd_j| / v_j and |qdd_j| / a_j over samples every dt, the same two from finite
// differences of the sampled positions and velocities, and the largest distance of a sample from
// the straight segment it belongs to.
struct Usage {
  double velocity = 0.0, acceleration = 0.0;        // from the sampled qd, qdd
  double fd_velocity = 0.0, fd_acceleration = 0.0;  // from differences of q and qd
  double off_segment = 0.0;                         // rad
};

Usage usage(const TimedPath& path, const JointDynamicsLimits& limits, double dt) {
  Usage u;
  const std::vector<PathState> states = sample_timed_path_every(path, dt);
  for (std::size_t i = 0; i < states.size(); ++i) {
    const PathState& s = states[i];
    u.velocity = std::max(u.velocity, s.qd.cwiseAbs().cwiseQuotient(limits.velocity).maxCoeff());
    u.acceleration =
        std::max(u.acceleration, s.qdd.cwiseAbs().cwiseQuotient(limits.acceleration).maxCoeff());
    if (i > 0) {
      const double h = s.t_s - states[i - 1].t_s;
      if (h < 0.5 * dt) continue;  // the final sample may be closer than dt
      const Eigen::VectorXd v = (s.q - states[i - 1].q) / h;
      const Eigen::VectorXd a = (s.qd - states[i - 1].qd) / h;
      u.fd_velocity =
          std::max(u.fd_velocity, v.cwiseAbs().cwiseQuotient(limits.velocity).maxCoeff());
      u.fd_acceleration =
          std::max(u.fd_acceleration, a.cwiseAbs().cwiseQuotient(limits.acceleration).maxCoeff());
    }
    // On segment k (t_k <= t <= t_k+1) the state lies on the straight line q_k -> q_k+1.
    std::size_t k = 0;
    while (k + 2 < path.t_s.size() && s.t_s > path.t_s[k + 1]) ++k;
    const Eigen::VectorXd d = path.waypoints[k + 1] - path.waypoints[k];
    const Eigen::VectorXd r = s.q - path.waypoints[k];
    const double along = d.squaredNorm() > 0 ? r.dot(d) / d.squaredNorm() : 0.0;
    u.off_segment = std::max(u.off_segment, (r - along * d).norm());
  }
  return u;
}

std::vector<Eigen::VectorXd> random_waypoints(std::mt19937& rng, int joints, int count) {
  std::uniform_real_distribution<double> u(-2.0, 2.0), small(-0.05, 0.05);
  std::vector<Eigen::VectorXd> w;
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd q(joints);
    // Some short segments (triangular profiles), some long ones (trapezoids).
    for (int j = 0; j < joints; ++j) q[j] = (k % 3 == 1 ? small(rng) : u(rng));
    if (k > 0 && k % 3 == 1) q += w.back();
    w.push_back(q);
  }
  return w;
}

JointDynamicsLimits random_limits(std::mt19937& rng, int joints) {
  std::uniform_real_distribution<double> v(0.3, 3.0), a(0.5, 8.0);
  JointDynamicsLimits limits{Eigen::VectorXd(joints), Eigen::VectorXd(joints)};
  for (int j = 0; j < joints; ++j) {
    limits.velocity[j] = v(rng);
    limits.acceleration[j] = a(rng);
  }
  return limits;
}

TEST(TimeParameterization, RespectsTheLimitsUnderDenseSampling) {
  std::mt19937 rng(41);
  int trapezoids = 0, triangles = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const int joints = 1 + trial % 7;
    const std::vector<Eigen::VectorXd> w = random_waypoints(rng, joints, 7);
    const JointDynamicsLimits limits = random_limits(rng, joints);
    const TimedPath path = time_parameterize(w, limits);
    ASSERT_EQ(path.t_s.size(), w.size());
    ASSERT_EQ(path.ramp_fraction.size(), w.size() - 1);
    EXPECT_EQ(path.t_s[0], 0.0);
    for (std::size_t k = 0; k + 1 < w.size(); ++k) {
      EXPECT_GT(path.t_s[k + 1], path.t_s[k]);
      EXPECT_GT(path.ramp_fraction[k], 0.0);
      EXPECT_LE(path.ramp_fraction[k], 0.5);
      (path.ramp_fraction[k] < 0.5 ? trapezoids : triangles) += 1;
    }
    // At each waypoint: exactly there, at rest.
    for (std::size_t k = 0; k < w.size(); ++k) {
      const PathState s = sample_timed_path(path, path.t_s[k]);
      EXPECT_LT((s.q - w[k]).cwiseAbs().maxCoeff(), 1e-12) << "waypoint " << k;
      EXPECT_LT(s.qd.cwiseAbs().maxCoeff(), 1e-9) << "waypoint " << k;
    }
    const Usage u = usage(path, limits, 1e-3);
    EXPECT_LE(u.velocity, 1.0 + 1e-9);
    EXPECT_LE(u.acceleration, 1.0 + 1e-9);
    EXPECT_LE(u.fd_velocity, 1.0 + 1e-9);
    EXPECT_LE(u.fd_acceleration, 1.0 + 1e-6);
    EXPECT_LT(u.off_segment, 1e-12);
    // Time-optimal for the shared profile: some joint uses its limit (within the sampling).
    EXPECT_GT(std::max(u.velocity, u.acceleration), 0.999);
  }
  EXPECT_GT(trapezoids, 10);
  EXPECT_GT(triangles, 10);
}

// The negative control: the same path run 10 % faster breaks a limit.
TEST(TimeParameterization, ScaledDownTimesViolateTheLimits) {
  std::mt19937 rng(43);
  for (int trial = 0; trial < 6; ++trial) {
    const int joints = 2 + trial;
    const JointDynamicsLimits limits = random_limits(rng, joints);
    TimedPath path = time_parameterize(random_waypoints(rng, joints, 5), limits);
    for (double& t : path.t_s) t *= 0.9;
    const Usage u = usage(path, limits, 1e-3);
    EXPECT_GT(std::max(u.velocity, u.acceleration), 1.1) << "trial " << trial;
    EXPECT_GT(std::max(u.fd_velocity, u.fd_acceleration), 1.05) << "trial " << trial;
  }
}

// One joint, v = 1 rad/s, a = 2 rad/s^2: 1 rad takes 0.5 s to reach 1 rad/s, 0.5 s at it and 0.5 s
// to stop (1.5 s); 0.1 rad never reaches the speed limit: 2 sqrt(0.1 / 2) s.
TEST(TimeParameterization, SingleSegmentDurationsAreAnalytic) {
  const JointDynamicsLimits limits{Eigen::VectorXd::Constant(1, 1.0),
                                   Eigen::VectorXd::Constant(1, 2.0)};
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  const TimedPath long_move = time_parameterize({zero, Eigen::VectorXd::Constant(1, 1.0)}, limits);
  EXPECT_NEAR(long_move.duration_s(), 1.5, 1e-12);
  EXPECT_NEAR(long_move.ramp_fraction[0], 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(sample_timed_path(long_move, 0.75).qd[0], 1.0, 1e-12);
  EXPECT_NEAR(sample_timed_path(long_move, 0.75).q[0], 0.5, 1e-12);
  const TimedPath short_move =
      time_parameterize({zero, Eigen::VectorXd::Constant(1, -0.1)}, limits);
  EXPECT_NEAR(short_move.duration_s(), 2.0 * std::sqrt(0.05), 1e-12);
  EXPECT_EQ(short_move.ramp_fraction[0], 0.5);
  EXPECT_NEAR(sample_timed_path(short_move, short_move.duration_s() / 2).qd[0],
              -std::sqrt(2.0 * 0.1), 1e-12);
  // A segment that moves nothing takes no time; one waypoint is a path of zero duration.
  const TimedPath still = time_parameterize({zero, zero}, limits);
  EXPECT_EQ(still.duration_s(), 0.0);
  EXPECT_EQ(time_parameterize({zero}, limits).duration_s(), 0.0);
  EXPECT_EQ(sample_timed_path_every(still, 0.01).size(), 1u);
  // Past the end: the goal, at rest.
  const PathState after = sample_timed_path(long_move, 10.0);
  EXPECT_EQ(after.q[0], 1.0);
  EXPECT_EQ(after.qd[0], 0.0);
}

// A planned path on the bridge, timed with the Denso limits, keeps every limit; the motion is the
// certified one (it stays on the planned segments).
TEST(TimeParameterization, PlannedBridgePathWithTheDensoLimits) {
  const testing::PlanScene& b = testing::bridge();
  const Eigen::VectorXd a =
      testing::from_deg({91.555092, -13.523382, 70.502701, 93.888438, -3.148224, 205.751708});
  const Eigen::VectorXd g =
      testing::from_deg({90.000321, 7.498657, 137.441670, 0.001155, -102.249713, 96.074458});
  const MotionPlan plan = plan_motion(b.problem, a, g, {});
  ASSERT_TRUE(plan.solved()) << plan.message;
  const JointDynamicsLimits limits = denso_vm6083_dynamics_limits();
  const TimedPath path = time_parameterize(plan.waypoints, limits);
  EXPECT_GT(path.duration_s(), 1.0);
  const Usage u = usage(path, limits, 2e-3);
  EXPECT_LE(u.velocity, 1.0 + 1e-9);
  EXPECT_LE(u.acceleration, 1.0 + 1e-9);
  EXPECT_LT(u.off_segment, 1e-12);
}

TEST(TimeParameterization, DefaultLimits) {
  const JointDynamicsLimits denso = denso_vm6083_dynamics_limits();
  validate_dynamics_limits(denso, 6);
  EXPECT_EQ(denso.velocity[0], 1.0);
  EXPECT_EQ(denso.velocity[5], 2.0);
  EXPECT_EQ(denso.acceleration[2], 2.0);
  EXPECT_EQ(denso.acceleration[3], 4.0);
  const JointDynamicsLimits seven = conservative_dynamics_limits(7);
  EXPECT_EQ(seven.velocity.size(), 7);
  EXPECT_EQ(seven.velocity[6], 2.0);
  EXPECT_THROW(conservative_dynamics_limits(0), InputError);
}

TEST(TimeParameterization, BadInputsAreInputErrors) {
  const JointDynamicsLimits good = conservative_dynamics_limits(2);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(2);
  auto expect_error = [](auto call, const std::string& field) {
    try {
      call();
      ADD_FAILURE() << "no InputError for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  JointDynamicsLimits bad = good;
  bad.velocity[1] = 0.0;
  expect_error([&] { time_parameterize({q, q}, bad); }, "velocity (rad/s) of joint 2");
  bad = good;
  bad.acceleration[0] = NAN;
  expect_error([&] { time_parameterize({q, q}, bad); }, "acceleration (rad/s^2) of joint 1");
  bad = good;
  bad.acceleration[1] = 1e-300;  // time stamps past any clock
  expect_error([&] { time_parameterize({q, q}, bad); }, "acceleration (rad/s^2) of joint 2");
  bad = good;
  bad.velocity[0] = kMinJointVelocityLimit * 0.99;
  expect_error([&] { validate_dynamics_limits(bad, 2); }, "at least 0.01 deg");
  bad = good;
  bad.velocity.setConstant(kMinJointVelocityLimit);  // the floors themselves pass
  bad.acceleration.setConstant(kMinJointAccelerationLimit);
  EXPECT_NO_THROW(validate_dynamics_limits(bad, 2));
  bad = good;
  bad.velocity.resize(3);
  expect_error([&] { validate_dynamics_limits(bad, 2); }, "expected 2 entries");
  expect_error([&] { time_parameterize({}, good); }, "waypoints: expected at least one");
  expect_error(
      [&] {
        time_parameterize({q, Eigen::VectorXd::Zero(3)}, good);
      },
      "waypoint 2: expected 2 joint values");
  Eigen::VectorXd nan = q;
  nan[1] = NAN;
  expect_error([&] { time_parameterize({q, nan}, good); }, "waypoint 2 joint 2");
  const TimedPath path = time_parameterize({q, Eigen::VectorXd::Ones(2)}, good);
  expect_error([&] { sample_timed_path_every(path, 0.0); }, "dt_s");
  expect_error([&] { sample_timed_path(path, NAN); }, "t_s");
  TimedPath broken = path;
  broken.ramp_fraction.clear();
  expect_error([&] { sample_timed_path(broken, 0.1); }, "ramp_fraction");
}

}  // namespace
}  // namespace sphereguard
