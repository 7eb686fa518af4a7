// The planning problem set of `sphereguard bench --plan`: regenerated with the stored seed it is
// bench/data/plan_problems.csv (and so is the compiled-in copy); every start and goal is within the
// limits and clear by brute force; the narrow problems' straight motions are not certified (and at
// least ten of them collide at a densely sampled configuration), the others' are.
#include "peer/plan_problems.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "plan/plan_fixtures.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/core/file_bytes.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/simd/kernel_isa.hpp"

namespace sphereguard::peer {
namespace {

using sphereguard::testing::dense_check;
using sphereguard::testing::kDeg;

const std::string kStoredCsv =
    std::string(SPHEREGUARD_SOURCE_DIR) + "/bench/data/plan_problems.csv";

std::vector<PlanningProblem> stored_problems() {
  return parse_plan_problems_csv(read_text_file(kStoredCsv, "problem set"), kStoredCsv);
}

// The regenerated set, built once.
const std::vector<PlanningProblem>& regenerated() {
  static const std::vector<PlanningProblem> problems =
      generate_plan_problems(bridge_planning(), kPlanProblemSeed);
  return problems;
}

// The stored set was written by the Release build (GCC 12, baseline x86-64) on the AVX-512 kernels,
// which give the same set as the AVX2 ones. The sanitizer build (clang, -O1) and the scalar kernels
// (SPHEREGUARD_ISA=scalar: no FMA in the float kinematics) round differently, and there the pose
// solver settles some waypoints of the cleaning paths in other, equally verified poses (J6 half a
// turn away, another elbow): they compare only what does not depend on the pose solver, the home
// pose and the random pairs.
bool path_poses_reproducible() {
#ifdef SPHEREGUARD_SANITIZED
  return false;
#else
  return kernel_isa() != "scalar";
#endif
}

TEST(PlanProblems, RegeneratedSetEqualsTheStoredCsv) {
  const std::vector<PlanningProblem>& fresh = regenerated();
  const std::vector<PlanningProblem> stored = stored_problems();
  ASSERT_EQ(fresh.size(), stored.size());
  // The CSV holds degrees to 6 decimals.
  constexpr double kTolerance = 1e-4 * kDeg;
  int compared = 0;
  for (std::size_t k = 0; k < fresh.size(); ++k) {
    SCOPED_TRACE("problem " + std::to_string(stored[k].id));
    EXPECT_EQ(fresh[k].id, stored[k].id);
    EXPECT_EQ(fresh[k].kind, stored[k].kind);
    EXPECT_EQ(fresh[k].note, stored[k].note);
    ASSERT_EQ(fresh[k].q_start.size(), 6);
    ASSERT_EQ(stored[k].q_start.size(), 6);
    if (!path_poses_reproducible() && stored[k].kind != PlanProblemKind::kRandom) continue;
    ++compared;
    EXPECT_EQ(fresh[k].narrow, stored[k].narrow);
    EXPECT_LE((fresh[k].q_start - stored[k].q_start).cwiseAbs().maxCoeff(), kTolerance);
    EXPECT_LE((fresh[k].q_goal - stored[k].q_goal).cwiseAbs().maxCoeff(), kTolerance);
  }
  EXPECT_GE(compared, 40);
  for (const PlanningProblem& p : fresh) {  // the home pose in every build
    if (p.kind == PlanProblemKind::kHomeToPath) {
      EXPECT_EQ(p.q_start, plan_home_configuration(bridge_planning()));
    }
  }
}

TEST(PlanProblems, CompiledInSetIsTheStoredCsv) {
  EXPECT_EQ(std::string(stored_plan_problems_csv()), read_text_file(kStoredCsv, "problem set"));
  EXPECT_EQ(stored_plan_problems().size(), stored_problems().size());
}

TEST(PlanProblems, AnotherSeedGivesAnotherSet) {
  // The negative control of the comparison above: the seed reaches the paths and the pairs.
  const std::vector<PlanningProblem> other = generate_plan_problems(bridge_planning(), 15);
  const std::vector<PlanningProblem>& fresh = regenerated();
  ASSERT_FALSE(other.empty());
  int differ = 0;
  for (std::size_t k = 0; k < std::min(other.size(), fresh.size()); ++k) {
    differ += other[k].q_goal.size() != fresh[k].q_goal.size() ||
              (other[k].q_goal - fresh[k].q_goal).cwiseAbs().maxCoeff() > 1e-3;
  }
  EXPECT_GT(differ, static_cast<int>(fresh.size()) / 2);
}

TEST(PlanProblems, SetHasEveryKindAndEnoughNarrowProblems) {
  const std::vector<PlanningProblem> problems = stored_problems();
  EXPECT_GE(problems.size(), 100u);
  int narrow = 0;
  std::vector<int> per_kind(5, 0);
  for (std::size_t k = 0; k < problems.size(); ++k) {
    EXPECT_EQ(problems[k].id, static_cast<int>(k) + 1);
    narrow += problems[k].narrow;
    ++per_kind[static_cast<std::size_t>(problems[k].kind)];
  }
  EXPECT_GE(narrow, 10);
  for (int count : per_kind) EXPECT_GE(count, 10);
  // Home is the default scene's robot.home_deg.
  EXPECT_LE(
      (problems.front().q_start - plan_home_configuration(bridge_planning())).cwiseAbs().maxCoeff(),
      1e-9);
}

TEST(PlanProblems, EveryStartAndGoalIsWithinTheLimitsAndClearByBruteForce) {
  const BridgePlanning& bridge = bridge_planning();
  const SphereSet& env = bridge.environment.spheres();
  for (const PlanningProblem& p : stored_problems()) {
    for (const Eigen::VectorXd* q : {&p.q_start, &p.q_goal}) {
      SCOPED_TRACE("problem " + std::to_string(p.id) + (q == &p.q_start ? " start" : " goal"));
      EXPECT_TRUE(joints_in_limits(bridge.problem.model, *q));
      EXPECT_GT(dense_check(bridge.problem.model, bridge.spheres, env, {*q, *q}).min_clearance,
                0.0);
    }
  }
}

TEST(PlanProblems, NarrowFlagIsTheStraightMotionsCertification) {
  const BridgePlanning& bridge = bridge_planning();
  const PoseProblem& problem = bridge.problem;
  PoseWorkspace ws = make_pose_workspace(problem);
  const Eigen::MatrixXd lever = sphere_lever_arms(problem.model, problem.spheres);
  int colliding = 0;
  for (const PlanningProblem& p : stored_problems()) {
    SCOPED_TRACE("problem " + std::to_string(p.id));
    EXPECT_EQ(certify_segment(problem, lever, p.q_start, p.q_goal, {}, ws).certified, !p.narrow);
    if (!p.narrow || colliding >= 10) continue;
    // The straight motion of a narrow problem, sampled every 0.05 deg until one collides.
    const Eigen::VectorXd d = p.q_goal - p.q_start;
    const long count = static_cast<long>(std::ceil(d.cwiseAbs().maxCoeff() / (0.05 * kDeg)));
    for (long s = 1; s < count; ++s) {
      forward_kinematics(problem.model, p.q_start + (double(s) / double(count)) * d, ws.kinematics);
      set_robot_bodies(problem, ws);
      if (collide(problem.environment, ws.bodies)) {
        ++colliding;
        break;
      }
    }
  }
  EXPECT_GE(colliding, 10);  // the straight motion of at least ten narrow problems collides
}

TEST(PlanProblems, CsvRoundTripsAndBadRowsAreRefused) {
  const std::string text = read_text_file(kStoredCsv, "problem set");
  EXPECT_EQ(plan_problems_csv(parse_plan_problems_csv(text, "stored")), text);
  const std::string header = text.substr(0, text.find('\n') + 1);
  const std::string row = "1,random,0,1,2,3,4,5,6,1,2,3,4,5,6,a note\n";
  EXPECT_EQ(parse_plan_problems_csv(header + row, "t").size(), 1u);
  auto message = [&](const std::string& csv) {
    try {
      parse_plan_problems_csv(csv, "t.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("id,kind\n").find("t.csv:1: expected the header"), std::string::npos);
  EXPECT_NE(message(header + "1,random,0,1,2,3\n").find("t.csv:2: expected 16 cells"),
            std::string::npos);
  EXPECT_NE(message(header + "1,sideways,0,1,2,3,4,5,6,1,2,3,4,5,6,n\n").find("unknown kind"),
            std::string::npos);
  EXPECT_NE(message(header + "1,random,2,1,2,3,4,5,6,1,2,3,4,5,6,n\n").find("column narrow"),
            std::string::npos);
  EXPECT_NE(message(header + "1,random,0,1,x,3,4,5,6,1,2,3,4,5,6,n\n").find("q2_start_deg"),
            std::string::npos);
}

}  // namespace
}  // namespace sphereguard::peer
