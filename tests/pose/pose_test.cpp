#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/pose/pose_solver.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/spherize/spherize.hpp"
#include "support/bridge_problem.hpp"
#include "support/pose_targets.hpp"
#include "support/random_configuration.hpp"

namespace sphereguard {
namespace {

using Fixture = testing::BridgeProblem;

Fixture& fixture() {
  static Fixture f;
  return f;
}

using testing::random_q;

PoseTarget target_of(const Fixture& f, const Eigen::VectorXd& q, PoseWorkspace& ws) {
  return testing::target_reached_at(f.robot, q, ws);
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

// A random configuration within the limits whose spheres clear the bridge by 1 cm.
Eigen::VectorXd random_free_q(const Fixture& f, std::mt19937& rng, PoseWorkspace& ws) {
  Eigen::VectorXd q;
  do {
    q = random_q(rng, f.robot);
  } while (!collision_free(f, q, ws));
  return q;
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
    const PoseTermJacobian analytic = ws.terms.df;
    const PoseTermVector f0 = ws.terms.f;
    PoseTermJacobian numeric(6, 6);
    const double h = 1e-6;
    bool witness_stable = true;
    for (int j = 0; j < 6; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      evaluate_pose_terms(f.problem, target, qp, false, ws);
      const PoseTermVector fp = ws.terms.f;
      const auto wp = ws.terms.clearances;
      evaluate_pose_terms(f.problem, target, qm, false, ws);
      const PoseTermVector fm = ws.terms.f;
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
  const Eigen::VectorXd q = random_free_q(f, rng, ws);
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
  const Eigen::VectorXd q = random_free_q(f, rng, ws);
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

// A robot sphere of 10 m sits metres deep in the structure: the obstacle term's exp(-k D) overflows
// the cost to infinity. The solve takes no step (a NaN step once reached the kinematics' input
// check and ended the whole job with "q[0]: expected a finite number") and reports the collision.
TEST(PoseSolver, ACostPastDoublesRangeEndsInAReportedFailure) {
  Fixture& f = fixture();
  RobotSpheres huge = f.spheres;
  huge.spheres.resize(1);
  huge.spheres[0].radius = 10.0;
  PoseProblem problem{f.robot, huge, f.env, {}, {}, 1.0};
  PoseWorkspace ws = make_pose_workspace(problem);
  std::mt19937 rng(4);
  const Eigen::VectorXd q = random_free_q(f, rng, ws);
  const PoseTarget target = target_of(f, q, ws);
  const PoseResult result = solve_pose(problem, target, q, {}, ws);
  EXPECT_FALSE(result.success);
  EXPECT_TRUE(result.q.allFinite());
  EXPECT_EQ(result.summary.stop, SolveStop::kNoDescent) << to_string(result.summary.stop);
  EXPECT_EQ(result.verification.failure_kind, "collision") << result.verification.failure;
  std::mt19937 restarts(1);
  const PoseResult cold = solve_pose_cold(problem, target, {}, 4, restarts, ws);
  EXPECT_FALSE(cold.success);
  EXPECT_TRUE(cold.q.allFinite());
}

// The reach bound holds for every configuration (the tip is never farther from the arm's base),
// and a target beyond it is reported out of reach with the margin instead of an aim error.
TEST(PoseSolver, TargetsOutOfReachAreNamedWithTheMargin) {
  Fixture& f = fixture();
  PoseWorkspace ws = make_pose_workspace(f.problem);
  const double reach = tip_reach_bound(f.robot);
  const Vec3 base = arm_origin_W(f.robot);
  std::mt19937 rng(11);
  double farthest = 0.0;
  for (int trial = 0; trial < 5000; ++trial) {
    forward_kinematics(f.robot, random_q(rng, f.robot), ws.kinematics);
    farthest = std::max(farthest, (ws.kinematics.X_WT.translation() - base).norm());
  }
  EXPECT_LE(farthest, reach);
  EXPECT_GT(farthest, 0.8 * reach);  // and not uselessly loose
  // Reachable targets (made from a pose) never count as out of reach.
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = random_q(rng, f.robot);
    const PoseTarget target = target_of(f, q, ws);
    const PoseVerification v = verify_pose(f.problem, target, q, ws);
    EXPECT_GE(v.reach_margin, 0.0);
    EXPECT_NE(v.failure_kind, "out of reach") << v.failure;
  }
  PoseTarget far;
  far.target = base + Vec3(reach + 0.3, 0.0, 0.0);  // 0.3 m beyond the tip's reach
  far.normal = Vec3::UnitX();
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  PoseVerification v = verify_pose(f.problem, far, q, ws);
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.failure_kind, "out of reach");
  EXPECT_NEAR(v.reach_margin, -0.3 + far.task.standoff + f.problem.tolerances.standoff, 1e-9);
  EXPECT_EQ(v.failure.rfind("out of reach (margin -0.195 m)", 0), 0u) << v.failure;
  // A stand-off larger than the arm can hold: also out of reach.
  PoseTarget near = far;
  near.target = base + Vec3(0.5, 0.0, 0.0);
  near.task.standoff = 100.0;
  v = verify_pose(f.problem, near, q, ws);
  EXPECT_EQ(v.failure_kind, "out of reach") << v.failure;
}

// A collision names the robot sphere and the structure part its witness sphere lies on.
TEST(PoseSolver, CollisionsNameTheRobotSphereAndTheStructurePart) {
  Fixture& f = fixture();
  const Structure structure = default_bridge_structure();
  PoseProblem named = f.problem;
  named.structure = &structure;
  PoseWorkspace ws = make_pose_workspace(named);
  std::mt19937 rng(5);
  PoseTarget target;
  int collisions = 0;
  for (int trial = 0; trial < 400 && collisions < 20; ++trial) {
    const Eigen::VectorXd q = random_q(rng, f.robot);
    const PoseVerification v = verify_pose(named, target, q, ws);
    if (v.collision_free || !v.joints_in_limits || v.failure_kind != "collision") continue;
    ++collisions;
    // The sphere with the smallest clearance and the box nearest its witness, by brute force.
    std::size_t worst = 0;
    for (std::size_t i = 0; i < ws.terms.clearances.size(); ++i) {
      if (ws.terms.clearances[i].clearance < ws.terms.clearances[worst].clearance) worst = i;
    }
    const Vec3 e =
        f.env.spheres().center(static_cast<std::size_t>(ws.terms.clearances[worst].witness));
    std::string part;
    double best = 1e9;
    for (const Box& box : structure.boxes) {
      const double d = std::max(0.0, signed_distance(box, e));
      if (d < best) {
        best = d;
        part = box.name;
      }
    }
    EXPECT_NE(v.failure.find("robot sphere '" + f.spheres.spheres[worst].name + "'"),
              std::string::npos)
        << v.failure;
    EXPECT_NE(v.failure.find(" on '" + part + "'"), std::string::npos) << v.failure;
    EXPECT_LT(best, 1e-6);  // centres lie on the surface
    // Negative control: without the structure no part is named.
    const PoseVerification bare = verify_pose(f.problem, target, q, ws);
    EXPECT_EQ(bare.failure.find(" on '"), std::string::npos) << bare.failure;
  }
  EXPECT_GE(collisions, 5);
}

}  // namespace
}  // namespace sphereguard
