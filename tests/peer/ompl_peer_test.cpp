// The OMPL peer of `sphereguard bench --plan`: RRTConnect with sphereguard's collide solves
// problems of the stored set; with certify_segment as its motion validator every segment of its
// paths is certified (and clear by brute force), with OMPL's discrete validator every state of its
// paths is valid; bad input is refused.
#include "peer/ompl_peer.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "peer/plan_problems.hpp"
#include "plan/plan_fixtures.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/core/file_bytes.hpp"
#include "sphereguard/query/queries.hpp"

namespace sphereguard::peer {
namespace {

using sphereguard::testing::dense_check;
using sphereguard::testing::kDeg;

// Problems 3 (home -> a left A-F route's start), 52 (the default A-F route's start at the web ->
// its end under the flange) and 85 (a random pair) of the stored set: all narrow.
std::vector<PlanningProblem> some_problems() {
  const std::string path = std::string(SPHEREGUARD_SOURCE_DIR) + "/bench/data/plan_problems.csv";
  const std::vector<PlanningProblem> all =
      parse_plan_problems_csv(read_text_file(path, "problem set"), path);
  std::vector<PlanningProblem> out;
  for (int id : {3, 52, 85}) out.push_back(all.at(static_cast<std::size_t>(id - 1)));
  return out;
}

// Budgets a sanitizer's slowdown does not reach.
constexpr double kGenerousMs = 60000.0;

TEST(OmplPeer, VersionIsOmpl15) {
  EXPECT_EQ(ompl_version().rfind("1.5.", 0), 0u) << ompl_version();
}

TEST(OmplPeer, CertifiedValidatorPathsPassCertifySegment) {
  const BridgePlanning& bridge = bridge_planning();
  const PoseProblem& problem = bridge.problem;
  seed_ompl(1);
  OmplOptions options;
  options.motion = OmplMotionCheck::kCertified;
  OmplPlanner planner(problem, options);
  PoseWorkspace ws = make_pose_workspace(problem);
  const Eigen::MatrixXd lever = sphere_lever_arms(problem.model, problem.spheres);
  for (const PlanningProblem& p : some_problems()) {
    SCOPED_TRACE("problem " + std::to_string(p.id));
    ASSERT_TRUE(p.narrow);
    const OmplPlan plan = planner.plan(p.q_start, p.q_goal, kGenerousMs);
    ASSERT_TRUE(plan.solved);
    ASSERT_GE(plan.waypoints.size(), 3u);  // narrow: not the straight motion
    EXPECT_LE((plan.waypoints.front() - p.q_start).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((plan.waypoints.back() - p.q_goal).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_GT(plan.states_checked, 0);
    EXPECT_GT(plan.motions_checked, 0);
    for (std::size_t k = 0; k + 1 < plan.waypoints.size(); ++k) {
      EXPECT_TRUE(certify_segment(problem, lever, plan.waypoints[k], plan.waypoints[k + 1], {}, ws)
                      .certified)
          << "segment " << k;
    }
    // Independently: brute-force clearances every 0.5 deg of the largest joint move.
    const testing::DenseCheck dense = dense_check(
        problem.model, bridge.spheres, bridge.environment.spheres(), plan.waypoints, 0.5 * kDeg);
    EXPECT_TRUE(dense.in_limits);
    EXPECT_GT(dense.min_clearance, 0.0);
  }
}

TEST(OmplPeer, DiscreteValidatorPathsHaveValidStates) {
  const BridgePlanning& bridge = bridge_planning();
  const PoseProblem& problem = bridge.problem;
  OmplPlanner planner(problem, {});
  // OMPL's default resolution: 1 % of the joint box's diagonal.
  double diagonal2 = 0.0;
  for (const Joint& j : problem.model.joints) diagonal2 += (j.max - j.min) * (j.max - j.min);
  EXPECT_NEAR(planner.longest_valid_segment(), 0.01 * std::sqrt(diagonal2), 1e-9);
  EXPECT_NEAR(planner.range(), 0.2 * std::sqrt(diagonal2), 1e-9);
  PoseWorkspace ws = make_pose_workspace(problem);
  for (const PlanningProblem& p : some_problems()) {
    SCOPED_TRACE("problem " + std::to_string(p.id));
    const OmplPlan plan = planner.plan(p.q_start, p.q_goal, kGenerousMs);
    ASSERT_TRUE(plan.solved);
    for (const Eigen::VectorXd& q : plan.waypoints) {
      EXPECT_TRUE(joints_in_limits(problem.model, q));
      forward_kinematics(problem.model, q, ws.kinematics);
      set_robot_bodies(problem, ws);
      EXPECT_FALSE(collide(problem.environment, ws.bodies));
    }
  }
}

// (c), the floor row: nothing is checked, so RRTConnect joins start and goal at its first
// connection, and on these narrow problems its paths run through the structure (the control that
// (a) and (b) do check something).
TEST(OmplPeer, UncheckedPlannerPathsRunThroughTheStructure) {
  const BridgePlanning& bridge = bridge_planning();
  const PoseProblem& problem = bridge.problem;
  seed_ompl(1);
  OmplOptions options;
  options.motion = OmplMotionCheck::kNone;
  OmplPlanner planner(problem, options);
  int colliding = 0;
  for (const PlanningProblem& p : some_problems()) {
    SCOPED_TRACE("problem " + std::to_string(p.id));
    const OmplPlan plan = planner.plan(p.q_start, p.q_goal, kGenerousMs);
    ASSERT_TRUE(plan.solved);
    EXPECT_EQ(plan.states_checked, 0);
    const auto dense =
        dense_check(problem.model, problem.spheres, problem.environment.spheres(), plan.waypoints);
    colliding += dense.min_clearance <= 0.0;
  }
  EXPECT_GE(colliding, 1);
}

TEST(OmplPeer, BadInputIsRefused) {
  const PoseProblem& problem = bridge_planning().problem;
  OmplOptions bad;
  bad.clearance = -1.0;
  EXPECT_THROW(OmplPlanner(problem, bad), InputError);
  bad = {};
  bad.longest_valid_segment_fraction = 2.0;
  EXPECT_THROW(OmplPlanner(problem, bad), InputError);
  OmplPlanner planner(problem, {});
  const Eigen::VectorXd home = plan_home_configuration(bridge_planning());
  EXPECT_THROW(planner.plan(home, Eigen::VectorXd::Zero(5), 100.0), InputError);
  EXPECT_THROW(planner.plan(home, home, 0.0), InputError);
}

}  // namespace
}  // namespace sphereguard::peer
