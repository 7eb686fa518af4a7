#include "sphereguard/path/joint_steps.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "sphereguard/job/bridge_job.hpp"

namespace sphereguard {
namespace {

constexpr double kTurn = 2.0 * M_PI;

// The Denso's DH geometry with every joint turning +-360 deg: each angle has two or three turn
// equivalents inside the limits.
RobotModel full_turn_denso() {
  RobotModel model = denso_vm6083();
  for (Joint& j : model.joints) {
    j.min = -kTurn;
    j.max = kTurn;
  }
  return model;
}

TEST(NearestTurns, PicksTheEquivalentNearestThePreviousInsideTheLimits) {
  RobotModel model = full_turn_denso();
  model.joints[1].min = -M_PI / 2;  // joint 2 keeps one equivalent only
  model.joints[1].max = 3 * M_PI / 4;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::VectorXd previous(6), q(6);
    for (int j = 0; j < 6; ++j) {
      const Joint& joint = model.joints[static_cast<std::size_t>(j)];
      previous[j] = joint.min + u(rng) * (joint.max - joint.min);
      q[j] = joint.min + u(rng) * (joint.max - joint.min);
    }
    const Eigen::VectorXd out = nearest_turns(model, previous, q);
    for (int j = 0; j < 6; ++j) {
      const Joint& joint = model.joints[static_cast<std::size_t>(j)];
      const double k = (out[j] - q[j]) / kTurn;
      EXPECT_NEAR(k, std::round(k), 1e-9) << "the same pose: a whole number of turns";
      EXPECT_GE(out[j], joint.min);
      EXPECT_LE(out[j], joint.max);
      // No other equivalent inside the limits is nearer (brute force over k).
      for (int kk = -3; kk <= 3; ++kk) {
        const double other = q[j] + kTurn * kk;
        if (other < joint.min || other > joint.max) continue;
        EXPECT_LE(std::abs(out[j] - previous[j]), std::abs(other - previous[j]) + 1e-12);
      }
    }
    EXPECT_EQ(out[1], q[1]);  // +-170 deg style limits: nothing to choose
  }
  // Negative control: an angle outside its limits is left alone (no equivalent is "inside").
  Eigen::VectorXd previous = Eigen::VectorXd::Zero(6), q = Eigen::VectorXd::Zero(6);
  q[1] = 3.0;  // above joint 2's 135 deg
  EXPECT_EQ(nearest_turns(model, previous, q)[1], 3.0);
}

TEST(NearestTurns, AWrappedSolverAnswerBecomesTheSmallStep) {
  const RobotModel model = full_turn_denso();
  Eigen::VectorXd previous(6), raw(6);
  previous << 0.5, -0.2, 1.3, -0.1, 1.5, -3.0;
  // 589.8 deg on joint 6 between neighbours: q6 = -3.0 + 589.8 deg is not inside +-360 deg, so
  // the raw answer is -3.0 + 10.294 - 2 pi = 1.011 rad: a step of 229.8 deg.
  raw = previous;
  raw[5] = -3.0 + 589.8 * M_PI / 180 - kTurn;
  raw[3] = -0.15 + kTurn;  // joint 4 a whole turn away, 0.05 rad moved
  const Eigen::VectorXd out = nearest_turns(model, previous, raw);
  EXPECT_NEAR(out[3], -0.15, 1e-12);
  EXPECT_NEAR(out[5], raw[5] - kTurn, 1e-12);
  EXPECT_LT(std::abs(out[5] - previous[5]), M_PI);
  EXPECT_GT(std::abs(raw[5] - previous[5]), M_PI);
  for (int j : {0, 1, 2, 4}) EXPECT_EQ(out[j], raw[j]);
}

TEST(JointSteps, StepsAboveTheBoundAreWarnedWithWaypointsAndJoint) {
  const RobotModel model = denso_vm6083();
  std::vector<std::optional<Eigen::VectorXd>> q(4, Eigen::VectorXd::Zero(6));
  (*q[1])[3] = 100.0 * M_PI / 180;  // joint 4: +100 deg from waypoint 1 to 2, back from 2 to 3
  q[2] = Eigen::VectorXd::Zero(6);
  q[3].reset();  // missing: no step to it
  const auto warnings = large_joint_steps(model, q, M_PI / 2, "waypoints");
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0].from, 0);
  EXPECT_EQ(warnings[0].joint, 3);
  EXPECT_NEAR(warnings[0].step, 100.0 * M_PI / 180, 1e-12);
  EXPECT_EQ(warnings[0].message,
            "joint 4 'j4' moves 100.0 deg between waypoints 1 and 2 "
            "(bound 90.0 deg)");
  EXPECT_EQ(warnings[1].from, 1);
  // Negative control: below the bound, nothing.
  EXPECT_TRUE(large_joint_steps(model, q, 101.0 * M_PI / 180, "waypoints").empty());
}

// A +-360 deg arm tracking a path from a warm start on the far side: random restarts find poses
// anywhere in the joint ranges, and every reported waypoint is the equivalent nearest the previous.
TEST(PathTracker, FullTurnJointsAreTrackedByTheNearestTurn) {
  Scene scene = default_scene();
  scene.robot.model = full_turn_denso();
  scene.task.path.waypoints = 10;
  BridgeJobOptions options;
  options.track.bidirectional = false;
  options.track.restarts = 24;
  scene.robot.start = Eigen::VectorXd::Zero(6);
  scene.robot.start << -2.9, 0.3, 0.2, 3.0, -1.0, 5.0;  // facing away from the path
  const BridgeRun run = run_bridge_job(scene, options);
  ASSERT_GE(run.track.solved, 5);
  Eigen::VectorXd previous = scene.robot.start;
  int compared = 0, restarted = 0;
  for (const WaypointResult& w : run.track.waypoints) {
    if (!w.solved) continue;
    EXPECT_TRUE(nearest_turns(scene.robot.model, previous, w.q) == w.q) << w.q.transpose();
    // Every other turn equivalent inside the limits is farther from the previous waypoint.
    for (int j = 0; j < 6; ++j) {
      for (const double other : {w.q[j] - kTurn, w.q[j] + kTurn}) {
        if (other < -kTurn || other > kTurn) continue;
        EXPECT_LE(std::abs(w.q[j] - previous[j]), std::abs(other - previous[j]));
      }
    }
    restarted += w.attempts > 1;
    previous = w.q;
    ++compared;
  }
  EXPECT_GE(compared, 5);
  EXPECT_GE(restarted, 1);  // the far warm start needs restarts, which land anywhere
}

}  // namespace
}  // namespace sphereguard
