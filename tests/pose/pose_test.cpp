#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/pose/pose_solver.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard {
namespace {

struct Fixture {
  RobotModel robot = denso_vm6083();
  RobotSpheres spheres = paper_spheres(robot);
  SphereIndex env{spherize(default_bridge_structure(), {}).spheres};
  PoseProblem problem{robot, spheres, env, {}, {}, 1.0};
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

Eigen::VectorXd random_q(std::mt19937& rng, const RobotModel& robot) {
  Eigen::VectorXd q(6);
  for (int j = 0; j < 6; ++j) {
    const Joint& joint = robot.joints[static_cast<std::size_t>(j)];
    std::uniform_real_distribution<double> u(joint.min, joint.max);
    q[j] = u(rng);
  }
  return q;
}

// Target that q reaches exactly: stand-off ahead of the tip along the nozzle axis.
PoseTarget target_of(const Fixture& f, const Eigen::VectorXd& q, PoseWorkspace& ws) {
  forward_kinematics(f.robot, q, ws.kinematics);
  PoseTarget target;
  const Vec3 axis = ws.kinematics.X_WT.linear().col(2);
  target.target = ws.kinematics.X_WT.translation() + target.standoff * axis;
  target.normal = -axis;
  return target;
}

bool collision_free(const Fixture& f, const Eigen::VectorXd& q, PoseWorkspace& ws) {
  forward_kinematics(f.robot, q, ws.kinematics);
  sphere_centres(f.spheres, ws.kinematics, ws.centres);
  std::vector<QuerySphere> bodies;
  for (std::size_t i = 0; i < ws.centres.size(); ++i) {
    bodies.push_back({ws.centres[i], f.spheres.spheres[i].radius});
  }
  return !collide(f.env, bodies, CollideRequest{0.01});
}

TEST(PoseTerms, AnalyticJacobianMatchesFiniteDifferences) {
  Fixture& f = fixture();
  PoseWorkspace ws = make_pose_workspace(f.problem);
  std::mt19937 rng(1);
  int checked = 0;
  for (int trial = 0; trial < 60 && checked < 25; ++trial) {
    const Eigen::VectorXd q = random_q(rng, f.robot);
    if (!collision_free(f, q, ws)) continue;
    // A target offset from the reachable one so that f0, f1, f3 are not zero.
    PoseTarget target = target_of(f, q, ws);
    target.target += Vec3(0.03, -0.02, 0.05);
    target.normal = Vec3(0.3, -0.2, -0.9).normalized();
    evaluate_pose_terms(f.problem, target, q, true, ws);
    const Matrix6 analytic = ws.terms.df;
    const Vector6 f0 = ws.terms.f;
    Matrix6 numeric;
    const double h = 1e-6;
    bool witness_stable = true;
    for (int j = 0; j < 6; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      evaluate_pose_terms(f.problem, target, qp, false, ws);
      const Vector6 fp = ws.terms.f;
      const auto wp = ws.terms.clearances;
      evaluate_pose_terms(f.problem, target, qm, false, ws);
      const Vector6 fm = ws.terms.f;
      for (std::size_t i = 0; i < wp.size(); ++i) {
        witness_stable = witness_stable && wp[i].witness == ws.terms.clearances[i].witness;
      }
      numeric.col(j) = (fp - fm) / (2 * h);
    }
    if (!witness_stable) continue;  // f5 is only piecewise smooth where the witness changes
    for (int i = 0; i < 6; ++i) {
      const double scale = std::max(1.0, numeric.row(i).cwiseAbs().maxCoeff());
      EXPECT_LT((analytic.row(i) - numeric.row(i)).cwiseAbs().maxCoeff(), 2e-5 * scale)
          << "term f" << i << " at trial " << trial << "\nanalytic " << analytic.row(i)
          << "\nnumeric  " << numeric.row(i) << "\nf " << f0.transpose();
    }
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(PoseSolver, ReachableTargetsAreSolvedAndVerified) {
  Fixture& f = fixture();
  PoseWorkspace ws = make_pose_workspace(f.problem);
  std::mt19937 rng(2);
  int tried = 0, solved = 0;
  for (int trial = 0; trial < 400 && tried < 60; ++trial) {
    const Eigen::VectorXd q_true = random_q(rng, f.robot);
    if (!collision_free(f, q_true, ws)) continue;
    const PoseTarget target = target_of(f, q_true, ws);
    // The true configuration itself passes verification.
    const PoseVerification truth = verify_pose(f.problem, target, q_true, ws);
    EXPECT_TRUE(truth.ok) << truth.failure;
    ++tried;
    // Warm start near the answer.
    Eigen::VectorXd start = q_true;
    for (int j = 0; j < 6; ++j)
      start[j] += 0.15 * std::uniform_real_distribution<double>(-1, 1)(rng);
    const PoseResult result = solve_pose(f.problem, target, start, {}, ws);
    if (result.success) {
      ++solved;
      EXPECT_LE(result.verification.aim_error, 0.002);
      EXPECT_LE(result.verification.standoff_error, 0.005);
      EXPECT_TRUE(result.verification.collision_free);
    }
  }
  EXPECT_GE(tried, 40);
  EXPECT_GE(solved, tried * 9 / 10) << solved << " of " << tried;
}

TEST(PoseSolver, FailedChecksAreReportedWithTheReason) {
  Fixture& f = fixture();
  PoseWorkspace ws = make_pose_workspace(f.problem);
  std::mt19937 rng(3);
  Eigen::VectorXd q;
  do {
    q = random_q(rng, f.robot);
  } while (!collision_free(f, q, ws));
  PoseTarget target = target_of(f, q, ws);
  PoseTarget sideways = target;
  const Vec3 axis = ws.kinematics.X_WT.linear().col(2);
  sideways.target += 0.01 * axis.unitOrthogonal();
  PoseVerification v = verify_pose(f.problem, sideways, q, ws);
  EXPECT_FALSE(v.ok);
  EXPECT_NEAR(v.aim_error, 0.01, 1e-9);
  EXPECT_NE(v.failure.find("aim error"), std::string::npos) << v.failure;

  PoseTarget far = target;
  far.target += 0.02 * axis;
  v = verify_pose(f.problem, far, q, ws);
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.failure.find("stand-off"), std::string::npos) << v.failure;

  PoseTarget tilted = target;
  tilted.normal = (-axis + 1.5 * axis.unitOrthogonal()).normalized();  // 56 deg off
  v = verify_pose(f.problem, tilted, q, ws);
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.failure.find("cone"), std::string::npos) << v.failure;

  Eigen::VectorXd outside = q;
  outside[1] = f.robot.joints[1].max + 0.1;
  v = verify_pose(f.problem, target, outside, ws);
  EXPECT_FALSE(v.joints_in_limits);
  EXPECT_FALSE(v.ok);

  // A configuration with the arm inside the deck collides.
  Eigen::VectorXd up = Eigen::VectorXd::Zero(6);  // straight up: flange at z = 1.095
  v = verify_pose(f.problem, target, up, ws);
  EXPECT_FALSE(v.collision_free);
  EXPECT_NE(v.failure.find("collision"), std::string::npos) << v.failure;
}

// The solve summary: stop reason, costs and counts; trial steps evaluate no Jacobian.
TEST(PoseSolver, SummaryStatesWhyAndHowTheSolveStopped) {
  Fixture& f = fixture();
  PoseWorkspace ws = make_pose_workspace(f.problem);
  std::mt19937 rng(4);
  Eigen::VectorXd q;
  do {
    q = random_q(rng, f.robot);
  } while (!collision_free(f, q, ws));
  const PoseTarget target = target_of(f, q, ws);
  Eigen::VectorXd start = q;
  for (int j = 0; j < 6; ++j) start[j] += 0.1;
  const PoseResult solved = solve_pose(f.problem, target, start, {}, ws);
  ASSERT_TRUE(solved.success) << solved.verification.failure;
  const SolveSummary& s = solved.summary;
  EXPECT_EQ(s.stop, SolveStop::kTaskTolerances) << to_string(s.stop);
  EXPECT_STREQ(to_string(s.stop), "converged on task tolerances");
  EXPECT_GT(s.initial_cost, s.final_cost);
  EXPECT_DOUBLE_EQ(s.final_cost, solved.cost);
  EXPECT_EQ(s.iterations, solved.iterations);
  EXPECT_GE(s.iterations, 1);
  EXPECT_EQ(s.jacobians, s.iterations + 1);  // the start and each accepted step
  EXPECT_GE(s.evaluations, s.jacobians);

  // One iteration allowed: stopped by the budget, the cost still decreased.
  PoseSolverOptions one;
  one.max_iterations = 1;
  const PoseResult short_solve = solve_pose(f.problem, target, start, one, ws);
  EXPECT_EQ(short_solve.summary.stop, SolveStop::kMaxIterations);
  EXPECT_EQ(short_solve.summary.iterations, 1);
  EXPECT_LT(short_solve.summary.final_cost, short_solve.summary.initial_cost);

  // A target 5 m away cannot be reached: the solve ends without meeting the task tolerances.
  PoseTarget away = target;
  away.target += Vec3(5.0, 0.0, 0.0);
  const PoseResult far = solve_pose(f.problem, away, start, {}, ws);
  EXPECT_FALSE(far.success);
  EXPECT_NE(far.summary.stop, SolveStop::kTaskTolerances) << to_string(far.summary.stop);
  EXPECT_GT(far.summary.final_cost, 1.0);
  // Rejected trial steps cost a residual evaluation each, never a Jacobian.
  EXPECT_EQ(far.summary.jacobians, far.summary.iterations + 1);
  EXPECT_GE(far.summary.evaluations, far.summary.jacobians);
}

}  // namespace
}  // namespace sphereguard
