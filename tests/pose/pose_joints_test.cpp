// The pose problem on arms with other joint counts than the Denso's 6: a 7-joint URDF arm and a
// 5-joint DH arm (tests/data/arms), solved from forward-kinematics targets and differentiated.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/robot_sources.hpp"
#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/pose/pose_solver.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/robot/sphere_models.hpp"
#include "support/pose_targets.hpp"
#include "support/random_configuration.hpp"

namespace sphereguard {
namespace {

// One arm of tests/data/arms with its spheres, the certified environment of its scene and the
// pose problem on them.
struct Arm {
  explicit Arm(const std::string& file)
      : scene(load_scene_file(std::string(SPHEREGUARD_TEST_DATA) + "/arms/" + file)),
        spheres(robot_spheres_for(scene.robot)),
        env(certified_environment(scene, spheres).spheres),
        problem{scene.robot.model, spheres, env, {}, {}, 1.0} {}
  Scene scene;
  RobotSpheres spheres;
  SphereIndex env;
  PoseProblem problem;
};

const Arm& arm(const std::string& file) {
  static const Arm iiwa("iiwa_like.yaml"), dh5("dh5.yaml");
  return file == "iiwa_like.yaml" ? iiwa : dh5;
}

using testing::random_q;

PoseTarget target_of(const Arm& a, const Eigen::VectorXd& q, PoseWorkspace& ws) {
  return testing::target_reached_at(a.problem.model, q, ws);
}

bool collision_free(const Arm& a, const Eigen::VectorXd& q, PoseWorkspace& ws) {
  forward_kinematics(a.problem.model, q, ws.kinematics);
  set_robot_bodies(a.problem, ws);
  return !collide(a.env, ws.bodies, CollideRequest{0.01});
}

class ArmPose : public ::testing::TestWithParam<std::pair<std::string, int>> {};

TEST_P(ArmPose, WorkspaceIsSizedForTheJoints) {
  const Arm& a = arm(GetParam().first);
  const int dof = GetParam().second;
  ASSERT_EQ(a.problem.model.num_joints(), dof);
  PoseWorkspace ws = make_pose_workspace(a.problem);
  EXPECT_EQ(ws.terms.df.rows(), 6);
  EXPECT_EQ(ws.terms.df.cols(), dof);
  Residuals r;
  ResidualJacobian J;
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(dof);
  evaluate_pose_terms(a.problem, PoseTarget{}, q, true, ws);
  weighted_residuals(a.problem.weights, ws.terms, q, q, r, &J);
  EXPECT_EQ(r.size(), 6 + dof);
  EXPECT_EQ(J.rows(), 6 + dof);
  EXPECT_EQ(J.cols(), dof);
}

TEST_P(ArmPose, AnalyticJacobianMatchesFiniteDifferences) {
  const Arm& a = arm(GetParam().first);
  const int dof = GetParam().second;
  PoseWorkspace ws = make_pose_workspace(a.problem);
  std::mt19937 rng(11);
  int checked = 0;
  for (int trial = 0; trial < 100 && checked < 25; ++trial) {
    const Eigen::VectorXd q = random_q(rng, a.problem.model);
    if (!collision_free(a, q, ws)) continue;
    PoseTarget target = target_of(a, q, ws);  // offset so that f0, f1, f3 are not zero
    target.target += Vec3(0.03, -0.02, 0.05);
    target.normal = Vec3(0.3, -0.2, -0.9).normalized();
    evaluate_pose_terms(a.problem, target, q, true, ws);
    const PoseTermJacobian analytic = ws.terms.df;
    ASSERT_EQ(analytic.cols(), dof);
    PoseTermJacobian numeric(6, dof);
    const double h = 1e-6;
    bool witness_stable = true;
    for (int j = 0; j < dof; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      evaluate_pose_terms(a.problem, target, qp, false, ws);
      const PoseTermVector fp = ws.terms.f;
      const auto wp = ws.terms.clearances;
      evaluate_pose_terms(a.problem, target, qm, false, ws);
      for (std::size_t i = 0; i < wp.size(); ++i)
        witness_stable = witness_stable && wp[i].witness == ws.terms.clearances[i].witness;
      numeric.col(j) = (fp - ws.terms.f) / (2 * h);
    }
    if (!witness_stable) continue;  // f5 is only piecewise smooth where the witness changes
    for (int i = 0; i < 6; ++i) {
      const double scale = std::max(1.0, numeric.row(i).cwiseAbs().maxCoeff());
      EXPECT_LT((analytic.row(i) - numeric.row(i)).cwiseAbs().maxCoeff(), 2e-5 * scale)
          << "term f" << i << " at trial " << trial << "\nanalytic " << analytic.row(i)
          << "\nnumeric  " << numeric.row(i);
    }
    // Negative control: the last joint's column matters (a Jacobian missing it would not match).
    PoseTermJacobian truncated = analytic;
    truncated.col(dof - 1).setZero();
    if (numeric.col(dof - 1).cwiseAbs().maxCoeff() > 1e-3) {
      EXPECT_GT((truncated - numeric).cwiseAbs().maxCoeff(), 1e-4);
    }
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST_P(ArmPose, ReachableTargetsAreSolvedAndVerified) {
  const Arm& a = arm(GetParam().first);
  PoseWorkspace ws = make_pose_workspace(a.problem);
  std::mt19937 rng(12);
  int tried = 0, solved = 0;
  for (int trial = 0; trial < 400 && tried < 40; ++trial) {
    const Eigen::VectorXd q_true = random_q(rng, a.problem.model);
    if (!collision_free(a, q_true, ws)) continue;
    const PoseTarget target = target_of(a, q_true, ws);
    const PoseVerification truth = verify_pose(a.problem, target, q_true, ws);
    if (!truth.ok) continue;  // e.g. the nozzle within a sphere's cutoff of the structure
    ++tried;
    Eigen::VectorXd start = q_true;
    for (int j = 0; j < start.size(); ++j)
      start[j] += 0.15 * std::uniform_real_distribution<double>(-1, 1)(rng);
    const PoseResult result = solve_pose(a.problem, target, start, {}, ws);
    ASSERT_EQ(result.q.size(), a.problem.model.num_joints());
    if (result.success) {
      ++solved;
      EXPECT_LE(result.verification.aim_error, 0.002);
      EXPECT_LE(result.verification.standoff_error, 0.005);
      EXPECT_TRUE(result.verification.collision_free);
      EXPECT_TRUE(result.verification.joints_in_limits);
    }
  }
  EXPECT_GE(tried, 30);
  EXPECT_GE(solved, tried * 9 / 10) << solved << " of " << tried;
  // Negative control: a target 10 m away is never reached.
  PoseTarget far;
  far.target = Vec3(10.0, 0.0, 0.0);
  std::mt19937 cold_rng(1);
  const PoseResult out = solve_pose_cold(a.problem, far, {}, 2, cold_rng, ws);
  EXPECT_FALSE(out.success);
  EXPECT_NE(out.verification.failure.find("out of reach"), std::string::npos)
      << out.verification.failure;
}

INSTANTIATE_TEST_SUITE_P(Arms, ArmPose,
                         ::testing::Values(std::make_pair(std::string("iiwa_like.yaml"), 7),
                                           std::make_pair(std::string("dh5.yaml"), 5)),
                         [](const auto& info) {
                           return "dof" + std::to_string(info.param.second);
                         });

// More joints than the pose problem's vectors hold are refused, naming the limit.
TEST(PoseProblem, RefusesMoreJointsThanItsVectorsHold) {
  const Arm& a = arm("dh5.yaml");
  RobotModel long_arm = a.problem.model;
  while (long_arm.num_joints() <= kMaxPoseJoints) long_arm.joints.push_back(long_arm.joints.back());
  const PoseProblem problem{long_arm, a.spheres, a.env, {}, {}, 1.0};
  try {
    make_pose_workspace(problem);
    FAIL() << "a " << long_arm.num_joints() << "-joint arm was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("1..12 joints, got 13"), std::string::npos) << e.what();
  }
  long_arm.joints.pop_back();  // 12 joints: accepted
  const PoseProblem twelve{long_arm, a.spheres, a.env, {}, {}, 1.0};
  EXPECT_EQ(make_pose_workspace(twelve).terms.df.cols(), kMaxPoseJoints);
}

}  // namespace
}  // namespace sphereguard
